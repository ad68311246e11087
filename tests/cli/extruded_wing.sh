#!/usr/bin/env bash
# A constant-section wing between two symmetry planes is the 2D airfoil
# (issue 15, verification): the NACA 0012 C-grid 60 × 12 extruded into
# three spanwise layers (-grid_extrude 0.6 -grid_extrude_nk 3), solved by
# the 3D code through the sub-commands, against the same grid in 2D.
#
# Why the answers must agree to round-off: every layer's cells have the 2D
# cells' section, their i and j faces the 2D face vectors times the layer
# depth, and the symmetry planes mirror the state, so the 3D residual of the
# 2D state spread over the layers is the 2D residual times the depth, its
# spanwise momentum zero; the 3D loads per unit span × chord
# (physics/loads.hpp: area = the y extent × chord 1) are the 2D ones per unit
# chord.
#
# The limiter's ε = (K h_f)³ takes h_f from the centroid distance along the
# face's grid line (physics/residual.hpp), the same on the in-plane faces of
# the extrusion as in 2D, so the default limiter is used. The reference chord
# and area are set to the 2D convention (-ref_chord 1 -ref_area 0.6: chord 1 x depth): a 3D grid's default c_ref is
# the wall's x-extent on the root plane, 1.0089 for this closed NACA 0012.
# The grid motion of the pitch mode is set alike: the blended perturbation
# (kd-tree Shepard weights over the nearest wall nodes) weighs wall nodes of
# every layer in 3D, another interior grid motion (pitch lfd loads 5e-4
# apart); the rigid motion, -lfd_deformation rigid, is the same field in 2D
# and 3D.
#
# Both steady solves go to the round-off floor (-steady_rtol 1e-13),
# both lfd solves to a true residual of 1e-13 (-lfd_rtol), so what is left
# is round-off, asserted at 1e-10 relative (C_D, near zero at Mach 0.5, at
# 1e-10 of C_L's size). Subsonic (Mach 0.5, α 1.25°) and transonic (Mach
# 0.8, α 1.25°: a shock on both surfaces, the limiter active); lfd pitch
# and plunge at k 0.1 and 0.5, transonic; the nonlinear time domain (one
# period of pitch, 0.5°, k 0.5, 16 steps, inner Newton to 1e-12), subsonic.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
GRID="-grid_airfoil naca0012 -grid_ni 60 -grid_ni_wake 10 -grid_nj 12 -grid_farfield 15 -quiet -moment_axis 0.25"
WING="-grid_extrude 0.6 -grid_extrude_nk 3 -ref_chord 1 -ref_area 0.6"
STEADY="-alpha 1.25 -steady_rtol 1e-13 -steady_atol 1e-16 -steady_write_vtk 0"
LFD="-lfd_modes pitch,plunge -lfd_k_red 0.1,0.5 -pitch_axis 0.25 -lfd_deformation rigid -lfd_rtol 1e-13 -lfd_write_vtk 0"

for mach in 0.5 0.8; do
  expect_ok "steady 2D, Mach $mach" "$SDEU" steady $GRID $STEADY -mach $mach -output_dir m${mach}_2d
  expect_ok "steady 3D, 3 layers, Mach $mach" "$SDEU" steady $GRID $WING $STEADY -mach $mach -output_dir m${mach}_3d
done
expect_ok "lfd 2D, Mach 0.8" "$SDEU" lfd $GRID $STEADY $LFD -mach 0.8 -output_dir m0.8_2d
expect_ok "lfd 3D, Mach 0.8" "$SDEU" lfd $GRID $WING $STEADY $LFD -mach 0.8 -output_dir m0.8_3d
UNSTEADY="-unsteady_mode pitch -unsteady_k_red 0.5 -unsteady_amplitude 0.5 -unsteady_periods 1 \
  -unsteady_steps_per_period 16 -unsteady_inner_rtol 1e-12 -pitch_axis 0.25 -lfd_deformation rigid -alpha 1.25"
expect_ok "unsteady 2D, Mach 0.5" "$SDEU" unsteady $GRID $UNSTEADY -mach 0.5 -output_dir m0.5_2d
expect_ok "unsteady 3D, Mach 0.5" "$SDEU" unsteady $GRID $WING $UNSTEADY -mach 0.5 -output_dir m0.5_3d
expect_ok "grid 3D" "$SDEU" grid $GRID $WING -output_dir m0.8_3d
expect_fail "layers without a depth" "grid_extrude_nk 3 needs -grid_extrude" "$SDEU" grid $GRID -grid_extrude_nk 3
expect_fail "zero layers" "grid_extrude_nk" "$SDEU" grid $GRID -grid_extrude 0.6 -grid_extrude_nk 0

cat > compare.py <<'PY'
import json
ok = True
for mach in ("0.5", "0.8"):
    a, b = json.load(open("m%s_2d/steady.json" % mach)), json.load(open("m%s_3d/steady.json" % mach))
    scale = abs(a["CL"])
    for key in ("CL", "CD", "CM"):
        err = abs(b[key] - a[key]) / max(abs(a[key]), scale if key == "CD" else 0.0)
        print("  steady Mach %s %s: 2D %.15f, 3D %.15f, rel. diff %.1e" % (mach, key, a[key], b[key], err))
        ok = ok and err < 1e-10
la = json.load(open("m0.8_2d/lfd.json"))["results"]
lb = json.load(open("m0.8_3d/lfd.json"))["results"]
ok = ok and len(la) == len(lb) == 4
for a, b in zip(la, lb):
    for key in ("CL", "CM"):
        za, zb = complex(*a[key]), complex(*b[key])
        err = abs(za - zb) / abs(za)
        print("  lfd %-6s k=%g %s: 2D %s, 3D %s, rel. diff %.1e (%d / %d Krylov its)"
              % (a["mode"], a["k_red"], key, za, zb, err, a["linear_iterations"], b["linear_iterations"]))
        ok = ok and a["mode"] == b["mode"] and a["k_red"] == b["k_red"] and err < 1e-10
a, b = json.load(open("m0.5_2d/unsteady_pitch_k0.5.json")), json.load(open("m0.5_3d/unsteady_pitch_k0.5.json"))
for key in ("CL", "CM"):
    za, zb = complex(*a[key]), complex(*b[key])
    err = abs(za - zb) / abs(za)
    print("  unsteady pitch k=0.5 %s_1: 2D %s, 3D %s, rel. diff %.1e" % (key, za, zb, err))
    ok = ok and err < 1e-10
g = json.load(open("m0.8_3d/grid.json"))
print("  grid.json: %s" % {k: g[k] for k in ("cells",) if k in g})
ok = ok and g.get("cells") == 3 * 60 * 12
raise SystemExit(0 if ok else 1)
PY
if python3 compare.py; then echo "ok   extruded wing = 2D airfoil to 1e-10: steady, lfd, unsteady"; else echo "FAIL extruded wing against 2D"; failures=$((failures+1)); fi
finish
