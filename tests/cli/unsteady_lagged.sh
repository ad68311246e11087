#!/usr/bin/env bash
# The inner solves of the time domain with lagged factors: the ILU kept
# across Newton iterations and time steps (-unsteady_pc_lag), with the exact
# operator (Newton) or with the factors' own Jacobian (-unsteady_operator
# lagged: a chord iteration). Either only changes how the inner problem
# R*(q) = 0 of each step is solved, not the problem: at the same inner
# tolerance (1e-8) the first harmonics equal those of the fresh
# factorization at every Newton iteration to well within what 1e-8 leaves
# (asserted 1e-6 relative), while the factorizations drop to the first step
# and the BDF1 -> BDF2 switch. A loose inner tolerance (1e-2) moves the
# harmonics by far less than the time step does.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
set +u
printf -- '-pitch_axis 0.5\n-moment_axis 0.5\n-output_dir o\n' > td.opts
C="td.opts $SMALL"
expect_ok "steady" "$SDEU" steady $C
TD="$SDEU unsteady $C -unsteady_k_red 0.5 -unsteady_amplitude 0.01 -unsteady_periods 2 -unsteady_steps_per_period 16
  -unsteady_inner_rtol 1e-8"
expect_ok "time domain, a factorization per Newton iteration" $TD -unsteady_pc_lag 1
cp o/unsteady.json fresh.json
expect_ok "time domain, lagged factors, exact operator" $TD -unsteady_pc_lag 1000
cp o/unsteady.json lagged.json
expect_ok "time domain, lagged factors and operator (chord)" $TD -unsteady_pc_lag 1000 -unsteady_operator lagged
cp o/unsteady.json chord.json
rel() { # relative difference of the first harmonics of CL and CM of two runs
  python3 -c "import json; a, b = (json.load(open(f)) for f in ('$1', '$2'))
print(max(abs(complex(*a[k]) - complex(*b[k])) / abs(complex(*b[k])) for k in ('CL', 'CM')))"
}
check "lagged factors: harmonics as fresh ($(rel lagged.json fresh.json))" "$(rel lagged.json fresh.json) < 1e-6"
check "chord: harmonics as fresh ($(rel chord.json fresh.json))" "$(rel chord.json fresh.json) < 1e-6"
f=$(json fresh.json '[j["pc_setups"], j["newton_iterations"], j["jacobian_assemblies"]]')
l=$(json lagged.json '[j["pc_setups"], j["newton_iterations"], j["jacobian_assemblies"]]')
c=$(json chord.json '[j["pc_setups"], j["newton_iterations"], j["jacobian_assemblies"]]')
echo "     (factorizations, Newton iterations, assemblies): fresh $f, lagged $l, chord $c"
check "fresh: one factorization and assembly per Newton iteration" "$f[0] == $f[1] == $f[2]"
check "lagged: factored at the first step and the BDF2 switch only" "$l[0] == 2 and $l[2] == $l[1]"
check "chord: assembled only with its factors" "$c[2] == $c[0] and $c[0] <= 4"
# a loose inner tolerance: each step's Newton error is 1e-2 of the
# predictor's (linear extrapolation), itself O(dt^2), so the harmonics move
# far less than the BDF2 error of 16 steps (1.6 % here, cli_timedomain);
# asserted 1e-4 relative (coarse LANN, 32 steps: 3e-6,
# bench/results/lann_m082/timedomain.txt)
expect_ok "time domain, inner tolerance 1e-2" $TD -unsteady_inner_rtol 1e-2
cp o/unsteady.json loose.json
check "inner tolerance 1e-2: harmonics as 1e-8 ($(rel loose.json fresh.json))" "$(rel loose.json fresh.json) < 1e-4"
check "inner tolerance 1e-2: fewer Newton iterations" "$(json loose.json 'j["newton_iterations"]') < $l[1]"
expect_fail "bad -unsteady_operator" "-unsteady_operator" $TD -unsteady_operator newton
finish
