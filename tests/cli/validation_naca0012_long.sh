#!/usr/bin/env bash
# Steady validation against Vassberg & Jameson (2010), "In pursuit of grid
# convergence for two-dimensional Euler solutions" (NACA 0012 with the sharp
# trailing edge, O-grids with the far field at ~150 chords):
#   Mach 0.5, α 1.25°: C_L = 0.1798 (1 %), C_D → 0 with refinement
#   Mach 0.8, α 1.25°: C_L = 0.348 … 0.352 (2 %, Richardson over three grids), C_D ≈ 0.0225
# Our C-grids have the far field at 150 chords as well (no vortex
# correction). Three grids, each spacing halved; Richardson extrapolation with
# the observed order p = log2(|c1 − c0| / |c2 − c1|), reported as observed
# (not clamped: an order far from the scheme's 2, such as the 3.7 of the
# transonic case, says the coarse grid is not in the asymptotic range, and
# then the extrapolation is no better than the finest grid). Fails when the
# lift does not converge monotonically (no Richardson extrapolation then),
# when the extrapolated or the finest-grid c_L is outside the reference
# band, when c_D at Mach 0.5 does not fall with refinement, or when c_D at
# Mach 0.8 on the finest grid is off 0.0225 by more than 3 % (its change
# from the middle grid is 1.3 %). Labelled long (about 10 minutes on 2 cores).
set -euo pipefail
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
    d1, d2 = cl[1] - cl[0], cl[2] - cl[1]
    monotone = d1 * d2 > 0 and abs(d2) < abs(d1)
    p = math.log(abs(d1) / abs(d2)) / math.log(2.0) if monotone else float("nan")
    ext = cl[2] + d2 / (2 ** p - 1) if monotone else float("nan")
    lo, hi = ref[0] * (1 - tol), ref[1] * (1 + tol)
    print("Mach %s: CL %s -> Richardson %.5f (observed order %.2f), reference %s +- %g %%, CD %s" % (
        m, " ".join("%.5f" % c for c in cl), ext, p, ref, 100 * tol, " ".join("%.5f" % c for c in cd)))
    checks = [("lift converges monotonically", monotone),
              ("Richardson c_L in [%.4f, %.4f]" % (lo, hi), monotone and lo <= ext <= hi),
              ("finest-grid c_L in [%.4f, %.4f]" % (lo, hi), lo <= cl[2] <= hi)]
    if m == "0.5": checks.append(("c_D falls with refinement (to 0)", cd[2] < cd[1] < cd[0]))
    if m == "0.8": checks.append(("finest-grid c_D within 3 %% of 0.0225 (%+.1f %%)" % (100 * (cd[2] / 0.0225 - 1)),
                                  abs(cd[2] / 0.0225 - 1) <= 0.03))
    for name, good in checks:
        print("  %s %s" % ("ok  " if good else "FAIL", name))
        ok = ok and good
raise SystemExit(0 if ok else 1)
PY
rc=0
python3 richardson.py > richardson.txt || rc=$?
cat richardson.txt
if [ $rc -eq 0 ]; then echo "ok   Richardson-extrapolated lift and drag within the references"; else echo "FAIL validation"; failures=$((failures+1)); fi
cp richardson.txt "$SRC/bench/results/validation_naca0012.txt" 2>/dev/null || true
finish
