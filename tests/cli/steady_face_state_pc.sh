#!/usr/bin/env bash
# -steady_jacobian face_states: the ILU is built from the first-order stencil
# of the exact Jacobian's Roe blocks at the face states (one assembly pass
# for both matrices) instead of the first-order Jacobian at the cell states.
# Only the preconditioner changes, so on the NACA 0012 at Mach 0.6, α 2°
# (coarse C-grid) the converged loads equal those of the first-order
# preconditioner to 1e-10 on one rank, on two ranks (block Jacobi of
# MPIBAIJ matrices written in place) and on the 3D path (3 layers); every
# solve converges in at most 2 more Newton steps and a quarter more
# GMRES iterations than with the first-order matrix.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
MPI=(mpirun --allow-run-as-root --oversubscribe)
CASE=(-grid_airfoil naca0012 -grid_ni_airfoil 32 -grid_ni_wake 8 -grid_nj 12 -mach 0.6 -alpha 2 -quiet
      -steady_write_vtk 0 -steady_write_cgns 0)
expect_ok "first order, np 1" "$SDEU" steady "${CASE[@]}" -output_dir fo1
expect_ok "face states, np 1" "$SDEU" steady "${CASE[@]}" -steady_jacobian face_states -output_dir fs1
expect_ok "first order, np 2" "${MPI[@]}" -np 2 "$SDEU" steady "${CASE[@]}" -output_dir fo2
expect_ok "face states, np 2" "${MPI[@]}" -np 2 "$SDEU" steady "${CASE[@]}" -steady_jacobian face_states -output_dir fs2
expect_ok "first order, 3D" "$SDEU" steady "${CASE[@]}" -grid_extrude 1 -grid_extrude_nk 3 -output_dir fo3
expect_ok "face states, 3D" "$SDEU" steady "${CASE[@]}" -grid_extrude 1 -grid_extrude_nk 3 \
  -steady_jacobian face_states -output_dir fs3
expect_fail "an unknown matrix is refused" "steady_jacobian" "$SDEU" steady "${CASE[@]}" -steady_jacobian cell_states \
  -output_dir bad
cat > check.py <<'PY'
import json, sys
L = lambda d: json.load(open(d + "/steady.json"))
ok = True
for fs, fo in (("fs1", "fo1"), ("fs2", "fo2"), ("fs3", "fo3")):
    a, b = L(fs), L(fo)
    dev = max(abs(a[k] - b[k]) for k in ("CL", "CD", "CM"))
    print("  %s: C_L %.12f, max load deviation from %s %.1e; Newton %d vs %d, GMRES %d vs %d"
          % (fs, a["CL"], fo, dev, a["nonlinear_iterations"], b["nonlinear_iterations"],
             a["linear_iterations"], b["linear_iterations"]))
    ok = ok and a["converged"] and dev <= 1e-10
    ok = ok and a["nonlinear_iterations"] <= b["nonlinear_iterations"] + 2
    ok = ok and a["linear_iterations"] <= 1.25 * b["linear_iterations"]
sys.exit(0 if ok else 1)
PY
expect_ok "loads equal, convergence comparable" python3 check.py
finish
