#!/usr/bin/env bash
# -lfd_reuse sweep remembers where reusing a preconditioner stopped paying
# (precond/frequency_sweep_solver.hpp): once a PC from another frequency had
# to be given up, it is not tried again that far from its own frequency, so
# every later frequency builds its own at once (no second failed attempt);
# where reuse pays, it is never given up. The reuse limit is fixed with
# -lfd_reuse_max_its so that the counts do not depend on measured times.
set -euo pipefail
source "$(dirname "$0")/lib.bash"

K=0.4,0.8,1.2,1.6,2,2.4 # 6 frequencies, equal steps
# counts over the pitch entries of lfd.json (the modes are stacked: one PC, one solve per frequency)
counts() { python3 -c "
import json; r=[e for e in json.load(open('$1/lfd.json'))['results'] if e['mode'] == 'pitch']
print(sum(e['preconditioner_built'] for e in r), sum(e['preconditioner_reuse_abandoned'] for e in r), len(r))"; }

# a C-grid (the NACA 0012 case, coarse): the fresh ILU is cheap, a reused one
# needs 14 iterations at the next frequency where a fresh one needs 10
# (sdeu lfd solves the steady state first)
C12="$SRC/cases/naca0012_m05.opts -grid_ni 90 -grid_ni_wake 10 -grid_nj 16 -quiet -lfd_write_vtk 0 -lfd_write_cgns 0"
expect_ok "C-grid sweep, reuse limit 12" "$SDEU" lfd $C12 -output_dir c -lfd_k_red $K -lfd_reuse sweep -lfd_reuse_max_its 12
read -r built abandoned n <<< "$(counts c)"
echo "     C-grid: $built PCs built, $abandoned reuse(s) given up, $n frequencies"
check "C-grid: one reuse tried and given up (at the second frequency)" "$abandoned == 1"
check "C-grid: then a PC per frequency, no second attempt ($built built for $n)" "$built == $n"
check "C-grid: the given-up solve is the second frequency's" \
  "[e['k_red'] for e in __import__('json').load(open('c/lfd.json'))['results'] if e['preconditioner_reuse_abandoned']][0] == 0.8"

# the H-grid (the parabolic arc, coarse): a PC reused across the sweep needs
# at most 12 iterations, within the limit of 20: kept for the whole sweep
CH="$SRC/cases/parabolic_m14.opts -grid_ni 60 -grid_ni_airfoil 30 -grid_nj 16 -quiet -lfd_write_vtk 0 -lfd_write_cgns 0"
expect_ok "H-grid sweep, reuse limit 20" "$SDEU" lfd $CH -output_dir h -lfd_k_red 0.2,0.4,0.6,0.8,1,1.2 -lfd_reuse sweep \
  -lfd_reuse_max_its 20
read -r built abandoned n <<< "$(counts h)"
echo "     H-grid: $built PCs built, $abandoned reuse(s) given up, $n frequencies"
check "H-grid: no reuse given up" "$abandoned == 0"
check "H-grid: one PC for the sweep" "$built == 1"
finish
