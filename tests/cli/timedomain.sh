#!/usr/bin/env bash
# The nonlinear time domain at small amplitude (0.01°) against the frequency
# domain: the first harmonic of c_L and c_M converges to sdeu lfd as the
# time step is halved, and the Richardson-extrapolated value agrees within
# 0.5 %. Coarse parabolic arc at Mach 1.4, pitch about mid-chord, k_red 0.5.
# (tests/cli/timedomain_long.sh does the three paper cases on the paper grids.)
source "$(dirname "$0")/lib.bash"
# the motion options in a case file: steady does not take them on its command line
printf -- '-pitch_axis 0.5\n-moment_axis 0.5\n-output_dir o\n' > td.opts
C="td.opts $SMALL"
expect_ok "steady" "$SDEU" steady $C
expect_ok "lfd" "$SDEU" lfd $C -lfd_k_red 0.5 -lfd_modes pitch -lfd_write_vtk 0
for n in 16 32 64; do
  expect_ok "time domain, $n steps per period" "$SDEU" unsteady $C -unsteady_k_red 0.5 -unsteady_amplitude 0.01 \
    -unsteady_periods 3 -unsteady_steps_per_period $n
  cp o/unsteady.json td$n.json
done
if python3 "$(dirname "$0")/timedomain_check.py" o/lfd.json td16.json td32.json td64.json; then
  echo "ok   time domain -> frequency domain"
else
  echo "FAIL time domain vs frequency domain"; failures=$((failures + 1))
fi
# a dual-time step short of its inner tolerance is reported per step, and
# far from it (one Newton iteration: ~1e5x) the run fails
expect_fail "inner Newton far from its tolerance" "time steps did not reach the inner tolerance" "$SDEU" unsteady $C \
  -unsteady_k_red 0.5 -unsteady_amplitude 0.01 -unsteady_periods 1 -unsteady_steps_per_period 16 -unsteady_inner_max_it 1
# marching to a periodic state: period by period until the first harmonics
# change by at most 1e-6; the result is that of the same number of fixed periods
TD="$SDEU unsteady $C -unsteady_k_red 0.5 -unsteady_amplitude 0.01 -unsteady_steps_per_period 16"
expect_ok "time domain to a periodic state" $TD -unsteady_periods 2 -unsteady_periodic_tol 1e-6
cp o/unsteady.json periodic.json
np=$(json periodic.json 'j["periods"]')
expect_ok "time domain, the same number of fixed periods" $TD -unsteady_periods "$np"
if [ "$(json periodic.json 'j["periodic"] and j["periodicity_error"] <= 1e-6 and j["periods"] > 2')" = True ] &&
   [ "$(json o/unsteady.json "abs(complex(*j['CL']) - complex(*$(json periodic.json 'j["CL"]'))) < 1e-12")" = True ]; then
  echo "ok   periodic state after $np periods, as the fixed march"
else
  echo "FAIL periodic state: $(json periodic.json '(j["periods"], j["periodicity_error"], j["periodic"])')"
  failures=$((failures + 1))
fi
expect_fail "no periodic state within the period limit" "no periodic state within -unsteady_max_periods 3" \
  $TD -unsteady_periods 2 -unsteady_periodic_tol 1e-14 -unsteady_max_periods 3
finish
