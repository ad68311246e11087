#!/usr/bin/env bash
# The 3D frequency domain at k = 0 against the nonlinear steady solver of
# the same discretization (issue 15, verification): the LANN wing at Mach
# 0.82 on a coarse C-H grid (80 x 16 x 20 cells, 14 spanwise on the wing),
# pitching about x = 0.621 root chords. The lfd k = 0 pitch derivative of
# C_L and C_M (rigid grid motion: the whole grid turns with the wing, the
# steady problem at another incidence) against the central difference of two
# steady solves at alpha 0.6 +- 0.05 deg: O(delta^2) apart where the solution
# is smooth in alpha, asserted within 0.2 %. The moment reference point is
# body-fixed in the lfd and fixed in the steady solves: the same point at
# k = 0 up to the pitch rotation, a second-order effect.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
CASE="$SRC/cases/lann_m082.opts"
GRID="-grid_ni 80 -grid_nj 16 -grid_nk 20 -grid_nk_wing 14 -grid_ni_wake 10 -grid_le_spacing 0.008
  -grid_te_spacing 0.02 -grid_wall_spacing 0.008 -quiet -steady_write_vtk 0 -steady_write_cgns 0"
expect_ok "steady alpha 0.65" "$SDEU" steady "$CASE" $GRID -alpha 0.65 -output_dir plus
expect_ok "steady alpha 0.55" "$SDEU" steady "$CASE" $GRID -alpha 0.55 -output_dir minus
expect_ok "lfd k = 0, pitch (rigid)" "$SDEU" lfd "$CASE" $GRID -lfd_k_red 0 -lfd_modes pitch -lfd_deformation rigid \
  -lfd_write_vtk 0 -lfd_write_cgns 0 -lfd_rtol 1e-9 -output_dir mean
cat > compare.py <<'PY'
import json, math, sys
d = math.radians(0.05)
p, m = json.load(open("plus/steady.json")), json.load(open("minus/steady.json"))
r = json.load(open("mean/lfd.json"))["results"][0]
ok = True
for key in ("CL", "CM"):
    fd = (p[key] - m[key]) / (2 * d)
    k0 = r[key]
    err = abs(k0[0] - fd) / abs(fd)
    print("  %s_alpha: steady central difference %.6f, lfd k=0 %.6f (Im %.1e), rel. error %.2e" % (key, fd, k0[0], k0[1], err))
    ok = ok and err < 2e-3 and abs(k0[1]) < 1e-9 * abs(k0[0])
print("  steady at alpha 0.65: CL %.5f CD %.5f CM %.5f (S_ref %.4f, c_ref %.4f)" % (p["CL"], p["CD"], p["CM"], p["ref_area"], p["ref_chord"]))
sys.exit(0 if ok else 1)
PY
check_cmd() { if python3 compare.py; then echo "ok   quasi-steady within 0.2 %"; else echo "FAIL quasi-steady"; failures=$((failures + 1)); fi; }
check_cmd
finish
