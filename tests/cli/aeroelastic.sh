#!/usr/bin/env bash
# `sdeu unsteady -unsteady_aeroelastic true`: the typical section coupled to
# the time domain (solvers/unsteady_aeroelastic.hpp), its input checks and the
# vacuum limit of the whole coupled path (grid motion, loads, structural BDF
# step, fixed point, fit).
#
# Vacuum limit: Isogai's section with mu = 1e6 at speed index 1e-3 on a coarse
# C-grid (NACA 64A010, Mach 0.6). The loads enter the structure as
# U_r^2/(pi mu) (C_up, 2 C_M) = V^2/pi (...) = 3e-7 (...) for the circulatory
# part and as 1/mu = 1e-6 of the section's mass for the apparent mass, so the
# response is the section's free vibration to about 1e-6: its frequencies are
# the vacuum ones, det(K - w^2 M_s) = 0, as BDF2 shows them at 32 steps a
# period (z = 1/(2 - sqrt(1 + 2 i w dtau)), ln(z)/dtau: frequency 0.70885
# instead of 0.71339, numerical damping -4.67e-4; flutter_time_integration.hpp).
# Asserted: frequency and growth rate of both branches within 1e-5 of the
# BDF2 image (measured: 4e-7 and 6e-7). A wrong BDF coefficient, velocity
# update or mass matrix moves them by 1e-3 or more.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
CASE="$SRC/cases/isogai_a.opts"
GRID="-grid_ni 80 -grid_ni_wake 10 -grid_nj 12 -grid_le_spacing 0.012 -grid_te_spacing 0.012 -grid_band_spacing 0.024 -grid_wall_spacing 0.012 -mach 0.6 -quiet"
AE="-unsteady_aeroelastic true -unsteady_initial_pitch 0.05"
fails_within "no speed index" 5 "needs -unsteady_speed_index" "$SDEU" unsteady "$CASE" $GRID $AE -output_dir bad
fails_within "hysteretic damping" 5 "no time-domain form" \
  "$SDEU" unsteady "$CASE" $GRID $AE -unsteady_speed_index 1 -flutter_damping 0.01,0 -output_dir bad
fails_within "nothing released" 5 "both 0: nothing to release" \
  "$SDEU" unsteady "$CASE" $GRID -unsteady_aeroelastic true -unsteady_speed_index 1 -output_dir bad
fails_within "fit after the end" 5 "fit_start 3 must be below -unsteady_periods 2" \
  "$SDEU" unsteady "$CASE" $GRID $AE -unsteady_speed_index 1 -unsteady_periods 2 -unsteady_fit_start 3 -output_dir bad
expect_ok "vacuum limit" "$SDEU" unsteady "$CASE" $GRID $AE -unsteady_speed_index 0.001 -flutter_mu 1e6 \
  -unsteady_periods 2 -unsteady_steps_per_period 32 -unsteady_fit_start 0.5 -output_dir vac
cat > vacuum.py <<'PY'
import cmath, json, math
j = json.load(open("vac/unsteady.json"))
s = j["structure"]
x, r2, sg = s["x_alpha"], s["r_alpha2"], s["omega_ratio"]
# det(K - w^2 M_s) = (r2 - x^2) w^4 - r2 (1 + sg^2) w^2 + sg^2 r2 = 0
A, B, C = r2 - x * x, -r2 * (1 + sg * sg), sg * sg * r2
w = sorted(math.sqrt((-B + e * math.sqrt(B * B - 4 * A * C)) / (2 * A)) for e in (-1, 1))
dtau = 2 * math.pi / j["steps_per_period"]
ok = True
for wi in w:
    z = 1 / (2 - cmath.sqrt(1 + 2j * wi * dtau))
    p = cmath.log(z) / dtau
    m = min(j["alpha_modes"], key=lambda m: abs(m["frequency_ratio"] - p.imag))
    good = abs(m["frequency_ratio"] - p.imag) < 1e-5 and abs(m["growth_rate"] - p.real) < 1e-5
    print("%s vacuum w %.5f: BDF2 image %.7f %+.7f, measured %.7f %+.7f" % (
        "ok  " if good else "FAIL", wi, p.imag, p.real, m["frequency_ratio"], m["growth_rate"]))
    ok = ok and good
r = j["response"]
good = abs(r["frequency_ratio"] - 0.7088) < 1e-3 and not r["growing"]
print("%s response = the lower branch, decaying" % ("ok  " if good else "FAIL"))
good2 = j["coupling_iterations_max"] <= 3 and j["uncoupled_steps"] == 0
print("%s coupling within 3 iterations a step (%d at most)" % ("ok  " if good2 else "FAIL", j["coupling_iterations_max"]))
raise SystemExit(0 if ok and good and good2 else 1)
PY
if python3 vacuum.py; then :; else failures=$((failures + 1)); fi
check "history written" "len(open('vac/unsteady_aeroelastic_history.csv').read().splitlines()) >= 64"
finish
