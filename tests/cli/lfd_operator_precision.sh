#!/usr/bin/env bash
# -lfd_operator_precision single (the Krylov operator's Jacobian stored as
# float, jacobian/shifted_operator.hpp) on the NACA 0012 at Mach 0.5, k 0.1,
# pitch and plunge: the loads equal those of the double operator to the solve
# tolerance, the true residual (taken with J in double; the single operator
# with sdeu's block ILU keeps J as float plus its bfloat16 residue instead,
# 2^-32 relative) meets it, and a tolerance below float's rounding
# (-lfd_rtol 1e-10) is still met: the solve goes on with J in double
# (restored from float plus residue), its loads within 1e-8 of the double
# operator's.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
CASE="$SRC/cases/naca0012_m05.opts"
LFD="-lfd_k_red 0.1 -lfd_write_vtk 0 -lfd_write_cgns 0 -quiet"
expect_ok "steady" "$SDEU" steady "$CASE" -output_dir d -quiet -steady_write_vtk 0 -steady_write_cgns 0
for r in 1e-5 1e-10; do
  mkdir -p "s$r"
  cp d/steady.* "s$r/"
  cp -r "s$r" "d$r"
  expect_ok "lfd, double operator, rtol $r" "$SDEU" lfd "$CASE" $LFD -lfd_rtol $r -output_dir "d$r"
  expect_ok "lfd, single operator, rtol $r" "$SDEU" lfd "$CASE" $LFD -lfd_rtol $r -output_dir "s$r" \
    -lfd_operator_precision single
done
cat > compare.py <<'PY'
import json, sys
rtol, tol = float(sys.argv[1]), float(sys.argv[2])
d = json.load(open("d%s/lfd.json" % sys.argv[1]))
s = json.load(open("s%s/lfd.json" % sys.argv[1]))
ok = "single-precision operator" in s["solver"] and "single-precision operator" not in d["solver"]
for a, b in zip(d["results"], s["results"]):
    for key in ("CL", "CM"):
        za, zb = complex(*a[key]), complex(*b[key])
        err = abs(za - zb) / abs(za)
        ok = ok and err < tol
        print("  rtol %g %s %s: double %.8f%+.8fi, single %.8f%+.8fi, rel. diff %.1e" % (rtol, a["mode"], key, za.real, za.imag, zb.real, zb.imag, err))
    print("  true residual: double operator %.2e, single %.2e" % (a["true_residual"], b["true_residual"]))
    ok = ok and b["true_residual"] <= rtol and a["true_residual"] <= rtol
# the float operator's own true residual (float + residue) met 1e-5 without J in double; 1e-10 needed it
fell = [r["operator_fallback_to_double"] for r in s["results"]]
print("  J in double restored: %s" % fell)
ok = ok and (any(fell) if rtol < 1e-8 else not any(fell))
sys.exit(0 if ok else 1)
PY
for pair in "1e-5 1e-4" "1e-10 1e-8"; do
  if python3 compare.py $pair; then echo "ok   single against double operator (rtol, loads tol: $pair)"
  else echo "FAIL single against double operator ($pair)"; failures=$((failures + 1)); fi
done
finish
