#!/usr/bin/env bash
# Order of accuracy of the lift with the second-order wall: NACA 0012 at
# Mach 0.5, α 1.25° on three C-grids, each spacing halved (120 × 24, 240 × 48,
# 480 × 96, far field at 20 chords with the point vortex). The observed order
# p = log2((C_L1 − C_L2)/(C_L2 − C_L3)) must be at least 1.8 (the scheme is
# second order; the first-order wall of before gave 1.4 on such a sequence;
# this one gives 1.84, and 80/160/320 only 1.75: the coarsest grid is not yet
# in the asymptotic range), and the Richardson value within 1 % of Vassberg &
# Jameson's 0.1798 (the 20-chord far field leaves about +0.3 %).
set -euo pipefail
source "$(dirname "$0")/lib.bash"
run() { # n
  local n=$1
  "$SDEU" steady -grid_airfoil naca0012 -grid_ni "$n" -grid_ni_wake $((n / 8)) -grid_nj $((n / 5)) -grid_farfield 20 \
    -grid_wall_spacing "$(python3 -c "print(0.004*160/$n)")" -grid_le_spacing "$(python3 -c "print(0.0025*160/$n)")" \
    -grid_te_spacing "$(python3 -c "print(0.004*160/$n)")" -mach 0.5 -alpha 1.25 -farfield_vortex true -quiet \
    -steady_max_it 80 -steady_write_vtk 0 -output_dir "n$n"
}
for n in 120 240 480; do expect_ok "steady on $n cells around" run $n; done
cat > order.py <<'PY'
import json, math
cl = [json.load(open("n%d/steady.json" % n))["CL"] for n in (120, 240, 480)]
p = math.log((cl[0] - cl[1]) / (cl[1] - cl[2])) / math.log(2.0)
ext = cl[2] + (cl[2] - cl[1]) / (2 ** p - 1)
print("  C_L %s: observed order %.2f, Richardson %.5f (Vassberg & Jameson 0.1798)" % (" ".join("%.5f" % c for c in cl), p, ext))
raise SystemExit(0 if p >= 1.8 and abs(ext / 0.1798 - 1) < 0.01 else 1)
PY
if python3 order.py; then echo "ok   lift converges at second order"; else echo "FAIL order of the lift"; failures=$((failures + 1)); fi
finish
