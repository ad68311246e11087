#!/usr/bin/env bash
# The time domain of the LANN wing on the coarse C-H grid (80 x 16 x 20 cells, the grid of
# tests/cli/wing_timedomain_long.sh): where a time step's time goes and what the inner solver
# settings do to the first harmonics (bench/results/lann_m082/timedomain.txt).
#
#   bash bench/lann_td_coarse.sh [BUILD_DIR] [SCRATCH]     (some 70 CPU-minutes)
#
# Runs steady and lfd (k 0.204), then sdeu unsteady at 0.25 deg (3 periods) with
#   base     a factorization per Newton iteration, inner rtol 1e-8, 1 period (-log_view)
#   lag      the same with lagged factors (-unsteady_pc_lag 1000), 1 period (-log_view)
#   r8 r1e-4 r1e-3 r1e-2   lagged factors, inner rtol 1e-8 ... 1e-2, 32 steps
#   s48      inner rtol 1e-2, 48 steps
#   a001s32  inner rtol 1e-2, 32 steps, 0.01 deg (the amplitude of the long test)
#   ilu0     ILU(0) instead of ILU(1), 1 period
# (chord: `run chord $P3 -unsteady_steps_per_period 32 -unsteady_inner_rtol 1e-3 -unsteady_operator
# lagged` was stopped by hand after 12 steps, 6-9 Newton iterations a step: not run here)
# and prints the harmonics per period (bench/td_harmonics.py). Each run's -log_view is in
# SCRATCH/<run>.log.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
B=${1:-$ROOT/build}
S=${2:-/tmp/sdeu_lann_td_coarse}
CASE=$ROOT/cases/lann_m082.opts
GRID="-grid_ni 80 -grid_nj 16 -grid_nk 20 -grid_nk_wing 14 -grid_ni_wake 10 -grid_le_spacing 0.008
  -grid_te_spacing 0.02 -grid_wall_spacing 0.008"
mkdir -p "$S/o"
"$B/sdeu" steady "$CASE" $GRID -output_dir "$S/o" -quiet -steady_write_vtk 0 -steady_write_cgns 0
"$B/sdeu" lfd "$CASE" $GRID -output_dir "$S/o" -quiet -lfd_k_red 0.204 -lfd_modes pitch -lfd_write_vtk 0 \
  -lfd_write_cgns 0 -lfd_rtol 1e-8
run() { # run TAG OPTIONS...: sdeu unsteady from the steady state, in SCRATCH/TAG
  local tag=$1
  shift
  mkdir -p "$S/$tag"
  cp "$S"/o/steady.* "$S/$tag/"
  /usr/bin/time -f "MAXRSS_KB %M user %U wall %e" "$B/sdeu" unsteady "$CASE" $GRID -output_dir "$S/$tag" \
    -unsteady_k_red 0.204 -log_view "$@" > "$S/$tag.log" 2>&1
}
P1="-unsteady_periods 1 -unsteady_steps_per_period 32"
P3="-unsteady_periods 3 -unsteady_pc_lag 1000"
run base $P1 -unsteady_pc_lag 1 -unsteady_inner_rtol 1e-8
run lag $P1 -unsteady_pc_lag 1000 -unsteady_inner_rtol 1e-8
for r in 1e-8 1e-4 1e-3 1e-2; do run r$r $P3 -unsteady_steps_per_period 32 -unsteady_inner_rtol $r; done
run s48 $P3 -unsteady_steps_per_period 48 -unsteady_inner_rtol 1e-2
run a001s32 $P3 -unsteady_steps_per_period 32 -unsteady_inner_rtol 1e-2 -unsteady_amplitude 0.01
run ilu0 $P1 -unsteady_pc_lag 1000 -unsteady_inner_rtol 1e-3 -unsteady_pc_factor_levels 0
cd "$S"
python3 "$ROOT/bench/td_harmonics.py" o/lfd.json base lag r1e-8 r1e-4 r1e-3 r1e-2 s48 a001s32 ilu0 --ref r1e-8
grep -E "^(UnstJacAssem|UnstKSPSolve|UnstResidual|PCSetUp|PCApply|MatMult |MAXRSS)" ./*.log
