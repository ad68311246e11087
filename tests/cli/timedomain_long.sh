#!/usr/bin/env bash
# Time domain against the frequency domain for the three paper cases on the
# paper grids, two frequencies each, steps per period 32, 64, 128: the
# Richardson-extrapolated first harmonics agree within 0.5 %.
#
# Amplitude 0.01° and 3 periods, except for the transonic NACA 64A010, where
# both are measured to matter (helper study, 2026-12-12; CM,1 error against
# lfd, extrapolated in the step): at k 0.1 the response at 0.01° is already
# nonlinear (0.84 % at 0.01°, 0.18 % at 0.003°, 0.04 % at 0.001°: the shock
# moves a fraction of a cell), and at k 0.404 the start-up transient of the
# shock decays slowly (C_L,1 0.73 % off after 3 periods at any amplitude,
# 0.08 % after 5, 0.01 % after 8). So that case runs at 0.001° and, at k 0.404,
# for at least 8 periods. Every run marches on past its first periods until
# the first harmonics change by at most 5e-4 over a period (a periodic state;
# the NACA 0012 needs about 5). Labelled long (about 13 minutes on 2 cores).
source "$(dirname "$0")/lib.bash"
check_case() { # case-file k [amplitude-deg periods]
  local c="$SRC/cases/$1.opts" k=$2 a=${3:-0.01} np=${4:-3} o="o_$1"
  expect_ok "$1 lfd k=$k" "$SDEU" lfd "$c" -output_dir $o -quiet -lfd_k_red $k -lfd_modes pitch -lfd_write_vtk 0 -lfd_rtol 1e-9
  for n in 32 64 128; do
    expect_ok "$1 time domain k=$k n=$n" "$SDEU" unsteady "$c" -output_dir $o -quiet -unsteady_k_red $k \
      -unsteady_amplitude $a -unsteady_periods $np -unsteady_periodic_tol 5e-4 -unsteady_steps_per_period $n
    cp $o/unsteady.json $o/td$n.json
  done
  if python3 "$(dirname "$0")/timedomain_check.py" $o/lfd.json $o/td32.json $o/td64.json $o/td128.json; then
    echo "ok   $1 k=$k"
  else
    echo "FAIL $1 k=$k"; failures=$((failures + 1))
  fi
}
check_case parabolic_m14 0.5
check_case parabolic_m14 1.0
check_case naca0012_m05 0.5
check_case naca0012_m05 2.0
check_case naca64a010_m0796 0.1 0.001 3
check_case naca64a010_m0796 0.404 0.001 8
finish
