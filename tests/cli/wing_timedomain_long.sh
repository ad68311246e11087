#!/usr/bin/env bash
# The 3D nonlinear time domain at small amplitude against the frequency
# domain (issue 15, verification): the LANN wing at Mach 0.82 pitching
# 0.01 deg about x = 0.621 root chords at k_red 0.204 on a coarse C-H grid
# (80 x 16 x 20 cells). The first harmonic of C_L and C_M of BDF2 dual time
# stepping (3 periods of 16, 32 and 64 steps, the moving C-H grid with its
# tip sheet and symmetry plane) converges as the step halves, and its
# Richardson-extrapolated value agrees with lfd within 0.5 %
# (timedomain_check.py, as for the 2D cases). Labelled long (123 s on the
# 2 shared cores with the case file's lagged ILU and inner rtol 1e-2; some
# 20 minutes before them).
set -euo pipefail
source "$(dirname "$0")/lib.bash"
set +u
GRID="-grid_ni 80 -grid_nj 16 -grid_nk 20 -grid_nk_wing 14 -grid_ni_wake 10 -grid_le_spacing 0.008
  -grid_te_spacing 0.02 -grid_wall_spacing 0.008 -quiet -output_dir o"
CASE="$SRC/cases/lann_m082.opts"
expect_ok "steady" "$SDEU" steady "$CASE" $GRID -steady_write_vtk 0 -steady_write_cgns 0
expect_ok "lfd" "$SDEU" lfd "$CASE" $GRID -lfd_k_red 0.204 -lfd_modes pitch -lfd_write_vtk 0 -lfd_write_cgns 0 -lfd_rtol 1e-8
for n in 16 32 64; do
  expect_ok "time domain, $n steps per period" "$SDEU" unsteady "$CASE" $GRID -unsteady_k_red 0.204 \
    -unsteady_amplitude 0.01 -unsteady_periods 3 -unsteady_steps_per_period $n
  cp o/unsteady.json td$n.json
done
if python3 "$(dirname "$0")/timedomain_check.py" o/lfd.json td16.json td32.json td64.json; then
  echo "ok   3D time domain -> frequency domain"
else
  echo "FAIL 3D time domain vs frequency domain"; failures=$((failures + 1))
fi
finish
