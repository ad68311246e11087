#!/usr/bin/env bash
# The block ILU's real factors (precond/block_ilu.hpp, real_factors): at
# k = 0, and with -lfd_ilu_real_below K at 0 < k_red <= K, the 5x5 bfloat16
# block ILU factors the real matrix J + omega V (at k = 0: J itself) in real
# arithmetic and stores it as real blocks. On a coarse LANN wing (3D, 5x5
# blocks, the case file's solver) at k 0, 0.1 and 0.3 with K = 0.2: lfd.json
# marks the solves preconditioned by real factors (k 0 always, 0.1 only with
# the option, 0.3 never) and the description names the option; the loads of
# both runs (the case file sets 0.3: 0 and 0.2 given), each solved to -lfd_rtol 1e-9, agree to 1e-7 (the preconditioner
# changes the iterations, not the solution); real-shifted factors that do
# not converge give way to the complex ones. Real-shifted factors need 5x5
# blocks in bfloat16: with 4x4 (2D) blocks, or other factors, a note names
# the option and it is ignored (the solve is the one without it, as for a
# case file's other ILU options under a PC that does not read them); a
# negative K is refused.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
CASE="$SRC/cases/lann_m082.opts"
G="-grid_ni 48 -grid_ni_wake 6 -grid_nj 10 -grid_nk 12 -grid_nk_wing 8 -grid_le_spacing 0.012 -grid_te_spacing 0.03
  -grid_wall_spacing 0.012 -quiet -steady_write_vtk 0 -steady_write_cgns 0"
LFD="-lfd_k_red 0,0.1,0.3 -lfd_modes pitch -lfd_rtol 1e-9 -lfd_write_vtk 0 -lfd_write_cgns 0"
expect_ok "steady" "$SDEU" steady "$CASE" $G -output_dir c
cp -r c r
expect_ok "lfd, complex factors at k > 0" "$SDEU" lfd "$CASE" $G $LFD -lfd_ilu_real_below 0 -output_dir c
expect_ok "lfd, real-shifted factors at k <= 0.2" "$SDEU" lfd "$CASE" $G $LFD -lfd_ilu_real_below 0.2 -output_dir r
cat > compare.py <<'PY'
import json, sys
a, b = (json.load(open(p + "/lfd.json")) for p in ("c", "r"))
ra, rb = a["results"], b["results"]
ok = len(ra) == len(rb) == 3
ok = ok and [x["real_preconditioner"] for x in ra] == [True, False, False]
ok = ok and [x["real_preconditioner"] for x in rb] == [True, True, False]
ok = ok and "real factors" in b["solver"] and "real factors" not in a["solver"]
for x, y in zip(ra, rb):
    for key in ("CL", "CM"):
        za, zb = complex(*x[key]), complex(*y[key])
        err = abs(za - zb) / abs(za)
        print("  k %.2f %s: %.2e apart (its %d complex, %d real-shifted)" % (x["k_red"], key, err, x["linear_iterations"], y["linear_iterations"]))
        ok = ok and err < 1e-7 and y["true_residual"] <= 1e-9 and x["true_residual"] <= 1e-9 and x["linear_iterations"] > 0
sys.exit(0 if ok else 1)
PY
check "real factors where asked, the same loads" "__import__('subprocess').call(['python3', 'compare.py']) == 0"
# real-shifted factors that fail (k 0.5 and 1 with the bound at 2, at most
# 20 iterations a solve: at k 0.5 the real factors of J + omega V do not
# reach the tolerance in 20, the complex ones do in 16) give way to the
# complex factors, said on the terminal and in lfd.json, not to double
# factors, and the bound is lowered below that frequency: k 1 complex too
"$SDEU" lfd "$CASE" $G -lfd_k_red 0.5,1 -lfd_modes pitch -lfd_write_vtk 0 -lfd_write_cgns 0 -lfd_ilu_real_below 2 \
  -lfd_ksp_max_it 20 -output_dir c > fallback.log 2>&1
grep "real-shifted block ILU did not converge" fallback.log
check "a failed real-shifted solve falls back to the complex factors" \
  "[(r['real_preconditioner'], r['real_preconditioner_fallback'], r['ilu_fallback_to_double'], r['true_residual'] <= 1e-5) for r in __import__('json').load(open('c/lfd.json'))['results']] == [(False, True, False, True), (False, False, False, True)]"
G2="-grid_airfoil naca0012 -grid_ni 48 -grid_ni_wake 6 -grid_nj 12 -mach 0.5 -quiet"
"$SDEU" lfd $G2 -lfd_ilu_precision half -lfd_ilu_real_below 0.2 -lfd_k_red 0.1 -lfd_write_vtk 0 -lfd_write_cgns 0 \
  -output_dir d2 > d2.log 2>&1
grep "note: -lfd_ilu_real_below" d2.log
check "2D (4x4 blocks): a note, the option ignored" \
  "'ignored' in open('d2.log').read() and not any(r['real_preconditioner'] for r in __import__('json').load(open('d2/lfd.json'))['results'])"
"$SDEU" lfd "$CASE" $G -lfd_k_red 0.1 -lfd_modes pitch -lfd_ilu_precision single -lfd_write_vtk 0 -lfd_write_cgns 0 \
  -output_dir c > single.log 2>&1
check "3D with single-precision factors: the case file's bound noted and ignored" \
  "'ignored' in open('single.log').read() and not any(r['real_preconditioner'] for r in __import__('json').load(open('c/lfd.json'))['results'])"
expect_fail "negative bound refused" "lfd_ilu_real_below" "$SDEU" lfd "$CASE" $G $LFD -lfd_ilu_real_below -1 -output_dir r
finish
