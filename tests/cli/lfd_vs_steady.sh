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
for a, b in zip(lfd, rig):
    for key in ("CL", "CM"):
        za, zb = complex(*a[key]), complex(*b[key])
        err = abs(za - zb) / abs(za)
        print("  k=%g %s blend %s rigid %s rel. diff %.2e" % (a["k_red"], key, za, zb, err))
        ok = ok and err < 5e-3
raise SystemExit(0 if ok else 1)
PY
if python3 compare.py; then echo "ok   lfd k=0 = steady finite difference; rigid = blend"; else echo "FAIL comparison"; failures=$((failures+1)); fi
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
