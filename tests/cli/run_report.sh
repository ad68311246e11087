#!/usr/bin/env bash
# `sdeu run`'s report (scripts/run_report.py): the summary and every figure
# from one python process, the figures drawn by parallel workers, the
# first-harmonic c_p figures on one reused figure. A figure drawn second on
# the reused figure must be the image a fresh figure gives, pixel for pixel,
# and the parallel run must draw what one worker draws.
set -euo pipefail
source "$(dirname "$0")/lib.bash"

expect_ok "run: 2 modes x 2 frequencies" "$SDEU" run $SMALL -lfd_k_red 0.5,1 -lfd_modes pitch,plunge -output_dir r
figs="loads_pitch loads_plunge cp_steady cp_pitch_k0.5 cp_pitch_k1 cp_plunge_k0.5 cp_plunge_k1 cp_pitch_all cp_plunge_all convergence"
for f in $figs; do
  if [ "$(stat -c %s r/$f.png 2>/dev/null || echo 0)" -gt 10000 ]; then echo "ok   r/$f.png drawn"; else
    echo "FAIL r/$f.png missing or empty"; failures=$((failures + 1)); fi
done
check "summary written, no temporary files left" \
  "'lfd' in open('r/summary.txt').read().lower() and not __import__('glob').glob('r/.*.tmp')"

# matplotlib's PNG files carry no time stamp: the same pixels give the same bytes
same() { cmp -s "$1" "$2"; }
# One worker, one harmonic file: cp_pitch_k1.png was drawn second on the
# reused figure in r, here it is drawn first; the figures of all the files
# here (loads, steady c_p, convergence) were drawn by parallel workers in r.
mkdir fresh && cp r/*.json r/steady_cp.csv r/steady_history.csv r/lfd_cp_pitch_k1.csv fresh/
expect_ok "one worker, one harmonic file" env SDEU_PLOT_JOBS=1 python3 "$SRC/scripts/plot_results.py" fresh
for f in cp_pitch_k1 loads_pitch loads_plunge cp_steady convergence; do
  if same r/$f.png fresh/$f.png; then echo "ok   $f.png: the same image"; else
    echo "FAIL $f.png differs between the run and one worker on a fresh figure"; failures=$((failures + 1)); fi
done
# the lfd stage starts the report (run_report.py --wait) as it begins: it draws
# the steady figures, then waits for "go"; the end of its input without "go"
# (the lfd stage failed) ends it with nothing more drawn
mkdir early && cp r/steady.json r/steady_cp.csv r/steady_history.csv r/lfd.json early/
expect_ok "--wait, the input ends without go: exit 0" sh -c "python3 '$SRC/scripts/run_report.py' early --wait < /dev/null"
check "--wait without go: only the steady figure, no summary" \
  "sorted(__import__('glob').glob('early/*.png')) == ['early/cp_steady.png'] and not __import__('os').path.exists('early/summary.txt')"
expect_fail "run: the lfd stage fails, the report with it" "lfd_rtol" "$SDEU" run $SMALL -lfd_k_red 0.5 -lfd_rtol -1 -output_dir bad
check "run failed in the lfd stage: no summary written" "not __import__('os').path.exists('bad/summary.txt')"
expect_fail "a bad SDEU_PLOT_JOBS is refused" "SDEU_PLOT_JOBS" env SDEU_PLOT_JOBS=two python3 "$SRC/scripts/plot_results.py" fresh
finish
