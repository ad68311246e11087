#!/usr/bin/env bash
# Lifting-surface limits of the 3D solver (issue 15, verification), thin
# rectangular wings of NACA 0003 sections at Mach 0.5, lift slopes from the
# lfd k = 0 pitch derivative (rigid motion) about the free stream at alpha 0,
# per S_ref = semispan x chord and c_ref = 1 (chord 1, the 2D convention):
#  * full-span aspect ratio A = 4 against the Helmbold / DATCOM formula
#    C_L,a = 2 pi A / (2 + sqrt(A^2 beta^2 / kappa^2 + 4)) (DATCOM 4.1.3.2,
#    unswept), kappa = c_l,a beta / (2 pi) from the 2D slope c_l,a of the
#    same section and slice grid (so the section's thickness effect is in
#    both); the formula is within about 3 % of lifting-surface theory at
#    this aspect ratio, and the coarse grid (80 x 16 cells a slice, 14
#    spanwise on the wing) adds a few per cent: asserted within 5 %, less
#    than the 3D effect itself (C_L,a / c_l,a = 0.57);
#  * a high aspect ratio, A = 32: its root section (y/s = 0) approaches the
#    2D airfoil, the deficit 1 − c_l,a(root)/c_l,a(2D) is below 10 % there
#    and at least twice smaller than at A = 8 (lifting-line theory: the
#    downwash at the root falls like 1/A).
set -euo pipefail
source "$(dirname "$0")/lib.bash"
SLICE="-grid_ni 80 -grid_nj 16 -grid_ni_wake 10 -grid_le_spacing 0.008 -grid_te_spacing 0.02 -grid_wall_spacing 0.008
  -grid_farfield 20 -mach 0.5 -alpha 0 -quiet -steady_write_vtk 0 -steady_write_cgns 0 -ref_chord 1"
LFD="-lfd_k_red 0 -lfd_modes pitch -pitch_axis 0.25 -moment_axis 0.25 -lfd_deformation rigid -lfd_write_vtk 0
  -lfd_write_cgns 0 -lfd_rtol 1e-8 -lfd_jacobian compact -lfd_pc_factor_levels 2 -lfd_pc_factor_mat_ordering_type rcm
  -lfd_ksp_type fbcgs"
for s in 2 4 16; do
  printf '# rectangular wing, NACA 0003, semispan %s chords\n0 0 0 1 0 naca0003\n%s 0 0 1 0 naca0003\n' "$s" "$s" > rect$s.wing
  expect_ok "lfd k = 0, semispan $s" "$SDEU" lfd -grid_wing rect$s.wing -grid_nk 20 -grid_nk_wing 14 $SLICE $LFD \
    -ref_area $s -wing_stations 0 -output_dir s$s
done
expect_ok "lfd k = 0, 2D" "$SDEU" lfd -grid_airfoil naca0003 $SLICE $LFD -output_dir 2d
cat > compare.py <<'PY'
import json, math, sys
beta = math.sqrt(1 - 0.5 ** 2)
cla2 = json.load(open("2d/lfd.json"))["results"][0]["CL"][0]
kappa = cla2 * beta / (2 * math.pi)
ok = True
A = 4.0
cla = json.load(open("s2/lfd.json"))["results"][0]["CL"][0]
helmbold = 2 * math.pi * A / (2 + math.sqrt(A * A * beta * beta / kappa ** 2 + 4))
err = cla / helmbold - 1
print("  2D c_l,a %.4f / rad (kappa %.4f); A = 4: C_L,a %.4f, Helmbold %.4f (%+.2f %%)" % (cla2, kappa, cla, helmbold, 100 * err))
ok = ok and abs(err) <= 0.05
deficit = {}
for s in (4, 16):
    j = json.load(open("s%d/lfd.json" % s))
    sec = j["results"][0]["sections"][0]
    clr = sec["cl"][0]
    deficit[s] = 1 - clr / cla2
    print("  A = %d: C_L,a %.4f, root section c_l,a %.4f, deficit against 2D %.2f %%"
          % (2 * s, j["results"][0]["CL"][0], clr, 100 * deficit[s]))
ok = ok and 0 < deficit[16] < 0.10 and deficit[16] <= 0.5 * deficit[4]
sys.exit(0 if ok else 1)
PY
if python3 compare.py; then echo "ok   lifting-surface limits"; else echo "FAIL lifting-surface limits"; failures=$((failures + 1)); fi
finish
