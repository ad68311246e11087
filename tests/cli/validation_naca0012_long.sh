#!/usr/bin/env bash
# Steady validation against Vassberg & Jameson (2010), "In pursuit of grid
# convergence for two-dimensional Euler solutions" (NACA 0012 with the sharp
# trailing edge, O-grids with the far field at ~150 chords):
#   Mach 0.5, α 1.25°: C_L = 0.1798 (1 %), C_D → 0 with refinement
#   Mach 0.8, α 1.25°: C_L = 0.348 … 0.352 (2 %, Richardson over three grids), C_D ≈ 0.0225
# Our C-grids have the far field at 150 chords as well (no vortex
# correction). Three grids, each spacing halved; Richardson extrapolation with
# the observed order. Labelled long (about 10 minutes on 2 cores).
source "$(dirname "$0")/lib.bash"
run() { # mach n
  local m=$1 n=$2 s
  s=$(python3 -c "print(0.004*160/$n)")
  "$SDEU" steady -grid_airfoil naca0012 -grid_ni $n -grid_ni_wake $((n / 8)) -grid_nj $((n / 5)) -grid_farfield 150 \
    -grid_wall_spacing $s -grid_le_spacing $(python3 -c "print(0.0025*160/$n)") -grid_te_spacing $s \
    -mach $m -alpha 1.25 -quiet -steady_max_it 150 -steady_write_vtk 0 -output_dir m${m}_n$n
}
for m in 0.5 0.8; do
  for n in 160 320 640; do expect_ok "steady Mach $m grid $n" run $m $n; done
done
cat > richardson.py <<'PY'
import json, math
ok = True
for m, ref, tol in (("0.5", (0.1798, 0.1798), 0.01), ("0.8", (0.348, 0.352), 0.02)):
    f = [json.load(open("m%s_n%d/steady.json" % (m, n))) for n in (160, 320, 640)]
    cl = [x["CL"] for x in f]; cd = [x["CD"] for x in f]
    p = math.log(abs(cl[0] - cl[1]) / abs(cl[1] - cl[2])) / math.log(2.0)
    p = min(max(p, 1.0), 3.0)
    ext = cl[2] + (cl[2] - cl[1]) / (2 ** p - 1)
    lo, hi = ref[0] * (1 - tol), ref[1] * (1 + tol)
    print("Mach %s: CL %s -> Richardson %.5f (order %.2f), reference %s, CD %s" % (
        m, " ".join("%.5f" % c for c in cl), ext, p, ref, " ".join("%.5f" % c for c in cd)))
    ok = ok and lo <= ext <= hi
    if m == "0.5": ok = ok and cd[2] < cd[1] < cd[0]
raise SystemExit(0 if ok else 1)
PY
if python3 richardson.py | tee richardson.txt; then echo "ok   Richardson-extrapolated lift within the references"; else echo "FAIL validation"; failures=$((failures+1)); fi
cp richardson.txt "$SRC/bench/results/validation_naca0012.txt" 2>/dev/null || true
finish
