#!/usr/bin/env bash
# The time-domain check of the flutter speed (issue 17, Deliver 7): Isogai's
# case A section (cases/isogai_a.opts), Mach 0.6, NACA 64A010 on a coarse
# C-grid (120 x 20). `sdeu flutter` gives the p-k flutter speed V_f on this
# grid; the coupled time domain released from 0.05 deg at 0.97 V_f must decay
# and at 1.03 V_f grow (64 steps per 2 pi/omega_alpha, 8 periods).
#
# Tolerances: p-k puts Re p = -0.014 and +0.017 at these speeds; BDF2 at this
# step damps an oscillation at the flutter frequency by 2e-3
# (flutter_time_integration.hpp, bdf2_image), well inside the margin. The
# frequency of the response is asserted within 1 % of the p-k frequency
# mapped by BDF2 (exact at Re p = 0; p-k's matched-k approximation moves it
# by O(Re p) off it). The speed where the measured Re p
# crosses zero (linear between the two speeds) is asserted within 1 % of
# V_f. Measured: Re p -0.01408 and +0.01270, frequencies -0.09 % and +0.12 %
# off p-k's BDF2 image, the crossing +0.15 % above V_f; 589 s (other jobs
# running). bench/results/aeroelastic_response.md has the same runs.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
CASE="$SRC/cases/isogai_a.opts"
GRID="-grid_ni 120 -grid_ni_wake 16 -grid_nj 20 -grid_le_spacing 0.008 -grid_band_spacing 0.016 -grid_wall_spacing 0.008 -mach 0.6 -quiet"
expect_ok "p-k flutter speed" "$SDEU" flutter "$CASE" $GRID -flutter_mach 0.6 -flutter_speeds 2000 -flutter_plots false -output_dir fl
VF=$(json fl/flutter.json 'j["points"][0]["speed_index"]')
for fac in 0.97 1.03; do
  mkdir -p v$fac
  cp fl/mach_0.6/steady.state v$fac/
  V=$(python3 -c "print('%.10g' % ($fac * $VF))")
  expect_ok "release at $fac V_f" "$SDEU" unsteady "$CASE" $GRID -unsteady_aeroelastic true -unsteady_speed_index $V \
    -unsteady_initial_pitch 0.05 -unsteady_periods 8 -unsteady_steps_per_period 64 -output_dir v$fac
done
cat > check.py <<'PY'
import cmath, json
fl = json.load(open("fl/flutter.json"))
pt = fl["points"][0]
br = fl["machs"][0]["branches"][pt["branch"]]
lo, hi = json.load(open("v0.97/unsteady.json")), json.load(open("v1.03/unsteady.json"))
ok = True
def need(name, cond):
    global ok
    print(("ok   " if cond else "FAIL ") + name)
    ok = ok and cond
def pk(v):
    s = br["speed_index"]
    i = max(k for k in range(len(s) - 1) if s[k] <= v)
    f = (v - s[i]) / (s[i + 1] - s[i])
    w = br["frequency_ratio"][i] + f * (br["frequency_ratio"][i + 1] - br["frequency_ratio"][i])
    g = br["damping"][i] + f * (br["damping"][i + 1] - br["damping"][i])
    return complex(0.5 * g * w, w)
for j in (lo, hi):
    dt = 2 * cmath.pi / j["steps_per_period"]
    p = pk(j["speed_index"])
    pd = cmath.log(1 / (2 - cmath.sqrt(1 + 2 * p * dt))) / dt
    r = j["response"]
    print("V %.5f: p-k %.5f%+.5fi, BDF2 %.5f%+.5fi, measured %.5f%+.5fi" % (
        j["speed_index"], p.real, p.imag, pd.real, pd.imag, r["growth_rate"], r["frequency_ratio"]))
    need("frequency within 1 % of p-k's (BDF2)", abs(r["frequency_ratio"] / pd.imag - 1) < 0.01)
need("decays at 0.97 V_f", not lo["response"]["growing"] and lo["response"]["growth_rate"] < 0)
need("grows at 1.03 V_f", hi["response"]["growing"] and hi["response"]["growth_rate"] > 0)
a, b = lo["response"]["growth_rate"], hi["response"]["growth_rate"]
v0 = lo["speed_index"] + (hi["speed_index"] - lo["speed_index"]) * (-a) / (b - a)
print("time-domain crossing V %.5f against p-k V_f %.5f (%+.2f %%)" % (v0, pt["speed_index"], 100 * (v0 / pt["speed_index"] - 1)))
need("crossing within 1 % of V_f", abs(v0 / pt["speed_index"] - 1) < 0.01)
need("coupling converged in every step", lo["uncoupled_steps"] == 0 and hi["uncoupled_steps"] == 0)
raise SystemExit(0 if ok else 1)
PY
if python3 check.py; then :; else failures=$((failures + 1)); fi
finish
