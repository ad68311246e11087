#!/usr/bin/env bash
# Time domain (0.01°) against the frequency domain for the three paper cases
# on the paper grids, two frequencies each, steps per period 32, 64, 128:
# the Richardson-extrapolated first harmonics agree within 0.5 %.
# Labelled long (about 15 minutes on 2 cores).
source "$(dirname "$0")/lib.bash"
check_case() { # case-file k
  local c="$SRC/cases/$1.opts" k=$2 o="o_$1"
  expect_ok "$1 lfd k=$k" "$SDEU" lfd "$c" -output_dir $o -quiet -lfd_k_red $k -lfd_modes pitch -lfd_write_vtk 0
  for n in 32 64 128; do
    expect_ok "$1 time domain k=$k n=$n" "$SDEU" unsteady "$c" -output_dir $o -quiet -unsteady_k_red $k \
      -unsteady_amplitude 0.01 -unsteady_periods 3 -unsteady_steps_per_period $n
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
check_case naca64a010_m0796 0.1
check_case naca64a010_m0796 0.404
finish
