#!/usr/bin/env bash
# The block ILU's fallback to double factors (precond/frequency_sweep_solver.cpp,
# iterate): a fresh ILU with bfloat16 or single-precision factors whose solve
# fails is factored again in double, once, and the solve restarted. Triggered
# here for certain: a Krylov method that is not flexible (bcgs, gmres) under
# factors applied in float arithmetic stalls near 1e-6 of the true residual,
# so -lfd_rtol 1e-9 fails with them and is met after the fallback. The loads
# then equal those of factors in double from the start, to the solver tolerance,
# and lfd.json says which solves fell back.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
G="-grid_airfoil naca0012 -grid_ni 64 -grid_ni_wake 8 -grid_nj 16 -mach 0.5 -quiet"
LFD="-lfd_jacobian compact -lfd_k_red 0.2,0.5 -lfd_modes pitch,plunge -lfd_ksp_type bcgs -lfd_rtol 1e-9 -lfd_write_vtk 0 -lfd_write_cgns 0"
expect_ok "steady" "$SDEU" steady $G -output_dir d -steady_write_vtk 0 -steady_write_cgns 0
for p in half single; do
  cp -r d "$p"
  if out=$("$SDEU" lfd $G $LFD -lfd_ilu_precision $p -output_dir "$p" 2>&1); then echo "ok   lfd, $p factors"; else
    echo "FAIL lfd, $p factors: non-zero exit"; echo "$out" | tail -5; failures=$((failures + 1)); fi
  check "the $p solve says it fell back" "'factored again in double' in '''$out'''"
done
expect_ok "lfd, double factors" "$SDEU" lfd $G $LFD -lfd_ilu_precision double -output_dir d
cat > compare.py <<'PY'
import json, sys
d = json.load(open("d/lfd.json"))
ok = not any(r["ilu_fallback_to_double"] for r in d["results"])
for p in ("half", "single"):
    f = json.load(open(p + "/lfd.json"))
    ok = ok and all(r["ilu_fallback_to_double"] for r in f["results"][:1])  # the first solve built the PC
    for a, b in zip(d["results"], f["results"]):
        assert a["mode"] == b["mode"] and a["k_red"] == b["k_red"]
        for key in ("CL", "CM"):
            za, zb = complex(*a[key]), complex(*b[key])
            err = abs(za - zb) / max(abs(za), 1e-3)
            print("%s %s k %g %s: %.2e" % (p, a["mode"], a["k_red"], key, err))
            ok = ok and err < 1e-7  # both solves to rtol 1e-9 of ||b||
        ok = ok and b["true_residual"] <= 1e-8
sys.exit(0 if ok else 1)
PY
check "loads equal to double factors', fallback flagged" "__import__('subprocess').call(['python3', 'compare.py']) == 0"
finish
