#!/usr/bin/env bash
# The frequency domain at k = 0 against finite differences of the nonlinear
# steady solver (the same discretization): pitch of a NACA 0012 at Mach 0.5
# about mid-chord on a coarse C-grid, steady solves with the grid pitched
# rigidly by ±δ (the pitch mode's own motion; rotating the free stream
# instead is not the same discrete problem, as MUSCL limits the Cartesian
# momentum components). Agreement to 0.1 % (central difference, O(δ²),
# δ = 0.05°). Also: rigid and blended grid deformation give the same loads
# within 0.5 %, a discretization difference. And the default linear-solve
# tolerance (1e-5) leaves the loads an iteration error below 1e-4 of their
# magnitude (against a solve to 1e-11): a tenth of the 0.1 % above.
#
# And the physics (the README's validation table): the lift slope against
# Prandtl–Glauert, and the aerodynamic centre. 2π/β = 7.255 / rad at Mach 0.5
# is thin-airfoil theory; thickness raises the inviscid slope, for a
# symmetric Joukowski section by the factor 1 + 4/(3√3) t/c = 1 + 0.77 t/c,
# 1.092 for t/c = 0.12, to 7.93 / rad. Asserted:
# c_L,α above the thin-airfoil 7.255 and within 5 % of 7.93, a tolerance for
# the coarse 120 × 20 grid and the far field at 15 chords without vortex
# correction (each lowers the lift by a few per cent), and less than the 9 %
# thickness effect itself, so a slope at the thin-airfoil value fails.
# Thin-airfoil theory puts the aerodynamic centre at x/c = 0.25 at every
# subsonic Mach number (Prandtl–Glauert scales c_L and c_M alike); thickness
# and compressibility beyond it move it by second-order amounts: asserted
# |x_ac − 0.25| ≤ 0.02, x_ac = 0.5 − c_M,α/c_L,α (c_M nose-up about 0.5).
set -euo pipefail
source "$(dirname "$0")/lib.bash"
GRID="-grid_airfoil naca0012 -grid_ni 120 -grid_ni_wake 16 -grid_nj 20 -grid_farfield 15 -quiet -moment_axis 0.5"
expect_ok "steady +0.05" "$SDEU" steady $GRID -mach 0.5 -grid_pitch 0.05 -grid_pitch_axis 0.5 -output_dir plus
expect_ok "steady -0.05" "$SDEU" steady $GRID -mach 0.5 -grid_pitch -0.05 -grid_pitch_axis 0.5 -output_dir minus
expect_ok "lfd k=0 (runs its own steady solve)" "$SDEU" lfd $GRID -mach 0.5 -alpha 0 -output_dir mean \
  -lfd_k_red 0,0.5 -lfd_modes pitch -pitch_axis 0.5 -lfd_write_vtk 0
expect_ok "lfd rigid" "$SDEU" lfd $GRID -mach 0.5 -alpha 0 -output_dir mean -lfd_k_red 0,0.5 -lfd_modes pitch \
  -pitch_axis 0.5 -lfd_deformation rigid -lfd_write_vtk 0
mv mean/lfd.json mean/lfd_rigid.json
expect_ok "lfd blend again" "$SDEU" lfd $GRID -mach 0.5 -alpha 0 -output_dir mean -lfd_k_red 0,0.5 -lfd_modes pitch \
  -pitch_axis 0.5 -lfd_write_vtk 0
cat > compare.py <<'PY'
import json, math
d = math.radians(0.05)
p, m = json.load(open("plus/steady.json")), json.load(open("minus/steady.json"))
lfd = json.load(open("mean/lfd.json"))["results"]
rig = json.load(open("mean/lfd_rigid.json"))["results"]
ok = True
for key in ("CL", "CM"):
    fd = (p[key] - m[key]) / (2 * d)
    k0 = rig[0][key]   # the rigidly pitched grid: the same discrete problem as the steady solves
    err = abs(k0[0] - fd) / abs(fd)
    print("  %s_alpha: steady central difference %.6f, lfd k=0 (rigid) %.6f (Im %.1e), rel. error %.2e" % (key, fd, k0[0], k0[1], err))
    ok = ok and err < 1e-3 and abs(k0[1]) < 1e-9 * abs(k0[0])
# Prandtl–Glauert with the thickness factor, and the aerodynamic centre
beta = math.sqrt(1 - 0.5 ** 2)
thin, thick = 2 * math.pi / beta, 2 * math.pi / beta * (1 + 0.77 * 0.12)
cla, cma = rig[0]["CL"][0], rig[0]["CM"][0]
x_ac = 0.5 - cma / cla
print("  CL_alpha %.4f / rad: thin-airfoil Prandtl-Glauert 2 pi / beta = %.4f, with 12 %% thickness %.4f (%+.1f %%)"
      % (cla, thin, thick, 100 * (cla / thick - 1)))
print("  aerodynamic centre x_ac = 0.5 - CM_alpha / CL_alpha = %.4f (thin-airfoil theory 0.25)" % x_ac)
ok = ok and thin < cla and abs(cla / thick - 1) <= 0.05 and abs(x_ac - 0.25) <= 0.02
for a, b in zip(lfd, rig):
    for key in ("CL", "CM"):
        za, zb = complex(*a[key]), complex(*b[key])
        err = abs(za - zb) / abs(za)
        print("  k=%g %s blend %s rigid %s rel. diff %.2e" % (a["k_red"], key, za, zb, err))
        ok = ok and err < 5e-3
raise SystemExit(0 if ok else 1)
PY
if python3 compare.py; then echo "ok   lfd k=0 = steady finite difference; rigid = blend; Prandtl-Glauert slope and x_ac"; else echo "FAIL comparison"; failures=$((failures+1)); fi
expect_ok "lfd default tolerance" "$SDEU" lfd $GRID -mach 0.5 -alpha 0 -output_dir mean -lfd_k_red 0.5,2 \
  -lfd_modes pitch,plunge -pitch_axis 0.5 -lfd_write_vtk 0
mv mean/lfd.json mean/lfd_default.json
expect_ok "lfd tight tolerance" "$SDEU" lfd $GRID -mach 0.5 -alpha 0 -output_dir mean -lfd_k_red 0.5,2 \
  -lfd_modes pitch,plunge -pitch_axis 0.5 -lfd_write_vtk 0 -lfd_rtol 1e-11
mv mean/lfd.json mean/lfd_tight.json
cat > tolerance.py <<'PY'
import json, math
dflt = json.load(open("mean/lfd_default.json"))["results"]
tight = json.load(open("mean/lfd_tight.json"))["results"]
ok = len(dflt) == len(tight) == 4
for a, b in zip(dflt, tight):
    za = [complex(*a[k]) for k in ("CL", "CM")]
    zb = [complex(*b[k]) for k in ("CL", "CM")]
    err = math.sqrt(sum(abs(x - y) ** 2 for x, y in zip(za, zb)) / sum(abs(y) ** 2 for y in zb))
    print("  k=%g %-6s default tolerance (%d its) vs 1e-11 (%d its): loads differ by %.1e relative"
          % (a["k_red"], a["mode"], a["linear_iterations"], b["linear_iterations"], err))
    ok = ok and err < 1e-4
raise SystemExit(0 if ok else 1)
PY
if python3 tolerance.py; then echo "ok   default tolerance: loads to 1e-4"; else echo "FAIL default tolerance"; failures=$((failures+1)); fi
finish
