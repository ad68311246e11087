#!/usr/bin/env bash
# `-steady_snes_test_jacobian` runs PETSc's own check of the assembled exact
# Jacobian (SNESTestJacobian: one-sided finite differences, error O(√ε) ≈ 1e-8)
# at the converged state of a small supersonic case with a lifting, limited
# solution; the relative Frobenius-norm difference must be below 1e-6.
source "$(dirname "$0")/lib.bash"
out=$("$SDEU" steady -grid_airfoil parabolic:0.03 -grid_ni 12 -grid_ni_airfoil 6 -grid_nj 6 -mach 1.4 -alpha 2 \
  -quiet -output_dir o -steady_snes_test_jacobian 2>&1)
echo "$out" | grep "||J - Jfd||_F/||J||_F ="
ratio=$(echo "$out" | sed -n 's/.*||J - Jfd||_F\/||J||_F = \([^,]*\),.*/\1/p' | head -1)
check "SNESTestJacobian relative difference $ratio < 1e-6" "float('${ratio:-nan}'.rstrip('.')) < 1e-6"
finish
