#!/usr/bin/env bash
# sdeu steady distributed over MPI ranks (issue 16), NACA 0012 at Mach 0.6,
# α 2°, on a coarse C-grid (48 × 12 cells: seconds):
#   - C_L, C_D, C_M on 2 and 3 ranks (3: an uneven split) within 1e-10 of
#     one rank (the Newton solve converges to ‖R‖/‖R0‖ 1e-12; block Jacobi
#     instead of ILU(1) changes the path, not the discrete solution);
#   - the dispatcher `sdeu` under mpirun launches sdeu-real on every rank;
#   - the state file (global natural order) is the same on 1 and 3 ranks to
#     1e-9, and a restart from it on another rank count (np 1 → np 2) starts
#     converged: at most one Newton step;
#   - the same with the far-field vortex (a circulation summed over ranks),
#     and on the 3D path (the grid extruded into 3 layers; its default cut on
#     3 ranks, ji, permutes the cells: the state file stays in natural order);
#   - block Jacobi and ASM sub-solvers come from options (-steady_pc_type asm);
#   - sdeu grid on 2 ranks writes the same grid files as on one (rank 0 writes).
set -euo pipefail
source "$(dirname "$0")/lib.bash"
MPI=(mpirun --allow-run-as-root --oversubscribe)
CASE=(-grid_airfoil naca0012 -grid_ni_airfoil 32 -grid_ni_wake 8 -grid_nj 12 -mach 0.6 -alpha 2 -quiet
      -steady_write_vtk 0 -steady_write_cgns 0)
expect_ok "np 1" "$SDEU" steady "${CASE[@]}" -output_dir np1
expect_ok "np 2" "${MPI[@]}" -np 2 "$SDEU" steady "${CASE[@]}" -output_dir np2
expect_ok "np 3" "${MPI[@]}" -np 3 "$SDEU" steady "${CASE[@]}" -output_dir np3
expect_ok "np 2, ASM" "${MPI[@]}" -np 2 "$SDEU" steady "${CASE[@]}" -output_dir asm -steady_pc_type asm \
  -steady_pc_asm_overlap 1 -steady_sub_pc_type ilu
expect_ok "np 1, vortex" "$SDEU" steady "${CASE[@]}" -output_dir v1 -farfield_vortex true
expect_ok "np 3, vortex" "${MPI[@]}" -np 3 "$SDEU" steady "${CASE[@]}" -output_dir v3 -farfield_vortex true
expect_ok "3D np 1" "$SDEU" steady "${CASE[@]}" -output_dir e1 -grid_extrude 1 -grid_extrude_nk 3
expect_ok "3D np 3" "${MPI[@]}" -np 3 "$SDEU" steady "${CASE[@]}" -output_dir e3 -grid_extrude 1 -grid_extrude_nk 3
expect_ok "np 2 restart from np 1" "${MPI[@]}" -np 2 "$SDEU" steady "${CASE[@]}" -output_dir restart \
  -steady_restart np1/steady.state
GRID=(-grid_airfoil naca0012 -grid_ni_airfoil 32 -grid_ni_wake 8 -grid_nj 12 -quiet)
expect_ok "grid np 1" "$SDEU" grid "${GRID[@]}" -output_dir g1
expect_ok "grid np 2" "${MPI[@]}" -np 2 "$SDEU" grid "${GRID[@]}" -output_dir g2
for f in grid.xyz grid.json; do
  if cmp -s "g1/$f" "g2/$f"; then echo "ok   $f of np 2 equal to np 1's"; else echo "FAIL $f of np 2 differs"; failures=$((failures + 1)); fi
done
cat > check.py <<'PY'
import json, sys
L = lambda d: json.load(open(d + "/steady.json"))
ok = True
one = L("np1")
for d, ref in (("np2", "np1"), ("np3", "np1"), ("asm", "np1"), ("restart", "np1"), ("v3", "v1"), ("e3", "e1")):
    j, one = L(d), L(ref)
    dev = max(abs(j[k] - one[k]) for k in ("CL", "CD", "CM"))
    print("  %-7s C_L %.12f C_D %.12f C_M %.12f: max deviation from %s %.1e, %d Newton steps, %s"
          % (d, j["CL"], j["CD"], j["CM"], ref, dev, j["nonlinear_iterations"], j["linear_solver"]))
    ok = ok and dev <= 1e-10
one = L("np1")
print("  np 1: %d Newton steps, %s" % (one["nonlinear_iterations"], one["linear_solver"]))
ok = ok and L("restart")["nonlinear_iterations"] <= 1
def state(d):  # the text state file: the values between "data" and "end"
    lines = open(d + "/steady.state").read().split("\n")
    i = lines.index("data")
    return [float(v) for l in lines[i + 1:lines.index("end")] for v in l.split()]
for d, ref in (("np3", "np1"), ("e3", "e1")):  # e3: the 3D grid's default cut ji permutes the cells (mesh/partition.hpp)
    a, b = state(ref), state(d)
    dq = max(abs(x - y) for x, y in zip(a, b))
    print("  state %s against %s: max |dq| %.1e" % (d, ref, dq))
    ok = ok and len(a) == len(b) and dq <= 1e-9
sys.exit(0 if ok else 1)
PY
if python3 check.py; then echo "ok   loads within 1e-10 of np 1, state within 1e-9, restart converged"
else echo "FAIL loads, state or restart across rank counts"; failures=$((failures + 1)); fi
finish
