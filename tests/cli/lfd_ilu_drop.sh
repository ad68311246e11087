#!/usr/bin/env bash
# Block dropping of the block ILU's small fill (-lfd_ilu_drop TAU,
# precond/block_ilu.hpp): with TAU > 0 the factors keep fewer blocks than the
# ILU(2) pattern (PetscInfo: "K of N blocks kept"), without it all of them;
# the loads of both solves, each to -lfd_rtol 1e-9, agree to 1e-7; a
# negative TAU is refused by name.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
G="-grid_airfoil naca0012 -grid_ni 64 -grid_ni_wake 8 -grid_nj 16 -mach 0.5 -quiet"
LFD="-lfd_jacobian compact -lfd_k_red 0.3 -lfd_modes pitch,plunge -lfd_ksp_type fbcgs -lfd_rtol 1e-9 -lfd_write_vtk 0 -lfd_write_cgns 0 -info"
expect_ok "steady" "$SDEU" steady $G -output_dir d -steady_write_vtk 0 -steady_write_cgns 0
cp -r d drop
"$SDEU" lfd $G $LFD -output_dir d > full.log 2>&1
"$SDEU" lfd $G $LFD -lfd_ilu_drop 0.02 -output_dir drop > drop.log 2>&1
kept() { grep -o "block ILU at omega [^:]*: [0-9]* of [0-9]* blocks kept" "$1" | head -1 | awk '{print $6, $8}'; }
read -r kf nf <<< "$(kept full.log)"
read -r kd nd <<< "$(kept drop.log)"
echo "kept blocks: $kf of $nf without dropping, $kd of $nd with -lfd_ilu_drop 0.02"
check "no dropping: every block of the ILU(2) pattern kept" "$kf == $nf and $nf > 0"
check "dropping at 0.02: fewer blocks, the same pattern analysed" "0 < $kd < $nd and $nd == $nf"
check "the description names the dropping" "'dropped' in __import__('json').load(open('drop/lfd.json'))['solver']"
cat > compare.py <<'PY'
import json, sys
a, b = (json.load(open(p + "/lfd.json"))["results"] for p in ("d", "drop"))
ok = len(a) == len(b) == 2
for x, y in zip(a, b):
    for key in ("CL", "CM"):
        za, zb = complex(*x[key]), complex(*y[key])
        err = abs(za - zb) / abs(za)
        print("%s %s: %.2e (its %d, %d)" % (x["mode"], key, err, x["linear_iterations"], y["linear_iterations"]))
        ok = ok and err < 1e-7 and y["true_residual"] <= 1e-9
sys.exit(0 if ok else 1)
PY
check "loads with dropping equal those without" "__import__('subprocess').call(['python3', 'compare.py']) == 0"
expect_fail "negative drop tolerance refused" "lfd_ilu_drop" "$SDEU" lfd $G $LFD -lfd_ilu_drop -1 -output_dir d
finish
