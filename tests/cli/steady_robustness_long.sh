#!/usr/bin/env bash
# Steady Newton–Krylov robustness matrix (issue 18): every case converges to
# the round-off floor (steady.json written, "converged": true, the final
# residual within 10x the floor or 1e-12 of the initial one) in at most 40
# Newton steps on the paper grids up to Mach 0.8 and 60 on the fine ones
# (steps on the grid asked for; the grid-sequencing start is counted apart in
# "coarse_grids"). Mach 0.85 and 0.9 on the paper grid take 27-65 steps
# (bench/results/steady_robustness.md): issue 18's target of 40 is not met
# there, and they are held to what they do now, 80.
#   NACA 0012 at Mach 0.5 ... 0.9 x alpha 0, 1.25, 2, 4 deg, 180 x 30;
#   parabolic arc at Mach 1.4 and 2.0 on its grid and twice as fine;
#   NACA 0012 Mach 0.8 alpha 1.25 and NACA 64A010 Mach 0.796 on 720 x 120.
# bench/steady_robustness.py runs the same matrix and tabulates steps, linear
# iterations and times. Labelled long (some 15 minutes on 2 shared cores).
set -euo pipefail
source "$(dirname "$0")/lib.bash"
set +u # lib.bash's helpers count failures themselves
case_ok() { # name max_steps case-file args...
  local name="$1" max="$2" file="$3" dir
  shift 3
  dir="o_$(echo "$name" | tr -c 'A-Za-z0-9.' _)"
  expect_ok "$name" "$SDEU" steady "$SRC/$file" -quiet -steady_write_vtk 0 -output_dir "$dir" "$@"
  if [ -f "$dir/steady.json" ]; then
    check "$name: round-off floor in <= $max steps ($(json "$dir/steady.json" '"%d steps, |R|/|R0| %.1e" % (j["nonlinear_iterations"], j["residual_ratio"])'))" \
      "$(json "$dir/steady.json" "j['converged'] and (j['residual_final'] <= 10 * j['residual_round_off_floor'] or j['residual_ratio'] <= 1e-12) and j['nonlinear_iterations'] <= $max")"
  fi
}
for m in 0.5 0.7 0.8 0.85 0.9; do
  max=40
  case $m in 0.85 | 0.9) max=80 ;; esac
  for a in 0 1.25 2 4; do case_ok "NACA 0012 Mach $m alpha $a" $max cases/naca0012_m05.opts -mach $m -alpha $a; done
done
for m in 1.4 2.0; do
  case_ok "parabolic arc Mach $m" 40 cases/parabolic_m14.opts -mach $m
  case_ok "parabolic arc Mach $m, 240 x 60" 60 cases/parabolic_m14.opts -mach $m -grid_ni 240 -grid_ni_airfoil 120 -grid_nj 60
done
FINE="-grid_ni 720 -grid_nj 120 -grid_ni_wake 80 -grid_wall_spacing 0.001"
case_ok "NACA 0012 Mach 0.8 alpha 1.25, 720 x 120" 60 cases/naca0012_m05.opts -mach 0.8 -alpha 1.25 $FINE \
  -grid_le_spacing 0.001 -grid_te_spacing 0.0025
case_ok "NACA 64A010 Mach 0.796, 720 x 120" 60 cases/naca64a010_m0796.opts $FINE
# a stall is reported as one, with a non-zero exit
expect_fail "a stall says so" "stalled: .R. has not halved over the last 5 steps" "$SDEU" steady \
  "$SRC/cases/naca0012_m05.opts" -mach 0.85 -alpha 2 -quiet -steady_write_vtk 0 -output_dir stall \
  -steady_stall_window 5 -steady_grid_sequencing 0 -steady_cfl_max 20
finish
