#!/usr/bin/env bash
# The far-field point vortex on the paper's 180 × 30 C-grid (the shipped
# case file, far field at 20 chords), NACA 0012 at α 1.25°:
#   - C_L within 2 % of 0.1798 at Mach 0.5 and within 3 % of 0.352 at Mach 0.8
#     (Vassberg & Jameson 2010, grid-converged, far field at ~150 chords);
#   - C_L with the far field at 10 and at 50 chords within 0.3 % of each other,
#     while the bare free stream there moves it by more than 1 % (the option
#     does something);
#   - lfd at k = 0 (pitch) against the central difference of two steady solves
#     at α ±0.05°: within 0.1 % (C_L and C_M).
set -euo pipefail
source "$(dirname "$0")/lib.bash"
CASE="$SRC/cases/naca0012_m05.opts"
steady() { local out=$1; shift; "$SDEU" steady "$CASE" -quiet -steady_write_vtk 0 -output_dir "$out" "$@"; }
expect_ok "Mach 0.5" steady m05 -alpha 1.25
expect_ok "Mach 0.8" steady m08 -mach 0.8 -alpha 1.25
for f in 10 50; do
  expect_ok "far field $f, vortex" steady f${f}_v -alpha 1.25 -grid_farfield $f
  expect_ok "far field $f, free stream" steady f${f}_p -alpha 1.25 -grid_farfield $f -farfield_vortex false
done
expect_ok "alpha +0.05" steady ap -alpha 0.05
expect_ok "alpha -0.05" steady am -alpha -0.05
expect_ok "lfd k 0 at alpha 0" "$SDEU" lfd "$CASE" -quiet -output_dir mean -lfd_k_red 0 -lfd_modes pitch -lfd_write_vtk 0
cat > check.py <<'PY'
import json, math
L = lambda d: json.load(open(d + "/steady.json"))
ok = True
for d, ref, tol in (("m05", 0.1798, 0.02), ("m08", 0.352, 0.03)):
    cl = L(d)["CL"]
    print("  %s: C_L %.5f, reference %.4f (%+.2f %%)" % (d, cl, ref, 100 * (cl / ref - 1)))
    ok = ok and abs(cl / ref - 1) < tol
v = abs(L("f10_v")["CL"] / L("f50_v")["CL"] - 1)
p = abs(L("f10_p")["CL"] / L("f50_p")["CL"] - 1)
print("  C_L far field 10 vs 50 chords: %.3f %% with the vortex, %.3f %% without" % (100 * v, 100 * p))
ok = ok and v < 3e-3 and p > 1e-2
d = math.radians(0.05)
r = [x for x in json.load(open("mean/lfd.json"))["results"] if x["mode"] == "pitch"][0]
for key in ("CL", "CM"):
    fd = (L("ap")[key] - L("am")[key]) / (2 * d)
    err = abs(r[key][0] / fd - 1)
    print("  %s_alpha: steady central difference %.5f, lfd k = 0 %.5f, rel. difference %.2e" % (key, fd, r[key][0], err))
    ok = ok and err < 1e-3
raise SystemExit(0 if ok else 1)
PY
if python3 check.py; then echo "ok   far-field vortex targets"; else echo "FAIL far-field vortex targets"; failures=$((failures + 1)); fi
finish
