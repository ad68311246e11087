#!/usr/bin/env bash
# `-steady_snes_test_jacobian` runs PETSc's own check of the assembled exact
# Jacobian (SNESTestJacobian: one-sided finite differences, error O(√ε) ≈ 1e-8)
# at the converged state of a small supersonic case with a lifting, limited
# solution; the relative Frobenius-norm difference must be below 1e-5. The
# one-sided difference's truncation error grows with the curvature of the
# van Albada limiter, whose ε (K h_f)³ on this 12 × 6 grid is small on the
# thin wall-normal faces: measured 1.9e-6 (2D and 3D supersonic) and 1.3e-7
# (subsonic C-grid); a Jacobian missing a term (the vortex coupling below)
# is off by 1.5e-4.
source "$(dirname "$0")/lib.bash"
out=$("$SDEU" steady -grid_airfoil parabolic:0.03 -grid_ni 12 -grid_ni_airfoil 6 -grid_nj 6 -mach 1.4 -alpha 2 \
  -quiet -output_dir o -steady_snes_test_jacobian 2>&1)
echo "$out" | grep "||J - Jfd||_F/||J||_F ="
ratio=$(echo "$out" | sed -n 's/.*||J - Jfd||_F\/||J||_F = \([^,]*\),.*/\1/p' | head -1)
check "SNESTestJacobian relative difference $ratio < 1e-5" "float('${ratio:-nan}'.rstrip('.')) < 1e-5"
# the same with the far-field point vortex (subsonic, lifting C-grid): the
# matrix then includes the vortex's rank-one coupling of far-field and wall
# cells, without which the difference is 1.5e-4 (measured)
out=$("$SDEU" steady -grid_airfoil naca0012 -grid_ni 64 -grid_ni_wake 8 -grid_nj 8 -grid_le_spacing 0.01 \
  -grid_te_spacing 0.02 -grid_wall_spacing 0.01 -mach 0.5 -alpha 2 \
  -farfield_vortex true -quiet -output_dir v -steady_snes_test_jacobian 2>&1)
echo "$out" | grep "||J - Jfd||_F/||J||_F ="
ratio=$(echo "$out" | sed -n 's/.*||J - Jfd||_F\/||J||_F = \([^,]*\),.*/\1/p' | head -1)
check "with the far-field vortex: relative difference $ratio < 1e-5" "float('${ratio:-nan}'.rstrip('.')) < 1e-5"
# the 3D path: the same supersonic case extruded into two layers between
# symmetry planes (5 × 5 blocks, symmetry faces, couplings across layers)
out=$("$SDEU" steady -grid_airfoil parabolic:0.03 -grid_ni 12 -grid_ni_airfoil 6 -grid_nj 6 -mach 1.4 -alpha 2 \
  -grid_extrude 0.5 -grid_extrude_nk 2 -quiet -output_dir o3 -steady_snes_test_jacobian 2>&1)
echo "$out" | grep "||J - Jfd||_F/||J||_F ="
ratio=$(echo "$out" | sed -n 's/.*||J - Jfd||_F\/||J||_F = \([^,]*\),.*/\1/p' | head -1)
check "3D, two layers: relative difference $ratio < 1e-5" "float('${ratio:-nan}'.rstrip('.')) < 1e-5"
finish
