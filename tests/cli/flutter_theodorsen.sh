#!/usr/bin/env bash
# `sdeu flutter` at Mach 0.2 on a thin section against the same typical
# section on Theodorsen's incompressible loads (-flutter_aero theodorsen, no
# flow solve). Section: Hodges & Pierce's example (a = -1/5, x_alpha = 1/10,
# r_alpha^2 = 6/25, omega_h/omega_alpha = 2/5, mu = 20), flutter near
# k_red = 0.59. Airfoil NACA 0006 on a coarse C-grid (120 x 24).
#
# Tolerance: sdeu's lift slope here is 6.56 / rad, 4.3 % above 2 pi
# (Prandtl-Glauert 1/beta = 1.021 at Mach 0.2, the thickness factor
# 1 + 0.77 t/c = 1.046 of the lift slope, less what the coarse grid's
# dissipation takes off). Loads larger by 1 + e lower the flutter dynamic
# pressure by about e, the speed by about e/2: about 2 %. Asserted: V_f within
# 2 %, w_f within 3 % of the Theodorsen solution. Both runs share the GAF ->
# section conversion (checked in tests/test_flutter.cpp); this test checks
# sdeu's GAFs and how flutter asks for them: the modes plunge (per chord, up)
# and pitch about x/c = (1 + a)/2, their order in lfd_gaf.txt, k on the chord.
# Checked by breaking them: the pitch axis at x/c = 1 + a fails the runs;
# on this test's GAFs, plunge taken as positive down gives no flutter at all,
# Q_plunge,pitch and Q_pitch,plunge halved give V_f +7 %, w_f -26 %. (A
# transposed GAF matrix gives the same flutter determinant: not detectable.)
# Also: p-k and k (V-g) agree within 0.5 % on sdeu's GAFs; the default k list
# with its refinement around k_f gives the same point as the explicit list; a
# failing Mach number (here Mach 5: a supersonic C-grid case the far-field
# vortex refuses) is reported and the sweep goes on.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
SEC="-flutter_a -0.2 -flutter_xalpha 0.1 -flutter_ralpha2 0.24 -flutter_omega_ratio 0.4 -flutter_mu 20 -quiet"
GRID="-grid_airfoil naca0006 -grid_ni 120 -grid_ni_wake 16 -grid_nj 24 -farfield_vortex true"
LFD="-lfd_jacobian compact -lfd_ksp_type fbcgs -lfd_stack_modes true -lfd_ilu_precision half"
fails_within "a mass matrix that is not positive definite" 5 "ralpha2.*must exceed x_alpha\^2" \
  "$SDEU" flutter $SEC -flutter_xalpha 0.6 -mach 0.2 -output_dir bad
fails_within "a misspelled option, before any solve" 5 "unknown option -flutter_mahc; did you mean -flutter_mach" \
  "$SDEU" flutter $SEC $GRID -flutter_mahc 0.3 -mach 0.2 -output_dir bad
expect_ok "theodorsen reference" "$SDEU" flutter $SEC -mach 0.2 -output_dir theo -flutter_plots false \
  -flutter_aero theodorsen -flutter_speed_range 0.2,0.8
expect_ok "sdeu p-k, explicit k list" "$SDEU" flutter $SEC $GRID $LFD -mach 0.2 -output_dir pk \
  -flutter_k_red 0,0.2,0.4,0.6,0.8,1.2 -flutter_speed_range 0.2,0.8
expect_ok "sdeu k method, default k list refined" "$SDEU" flutter $SEC $GRID $LFD -output_dir pk \
  -flutter_mach 0.2,5 -flutter_method k -flutter_speed_range 0.2,0.8 -flutter_plots false -output_dir vg
cat > compare.py <<'PY'
import json
t = json.load(open("theo/flutter.json"))["points"][0]
p = json.load(open("pk/flutter.json"))
k = json.load(open("vg/flutter.json"))
pp, kp = p["points"][0], k["points"][0]
print("Theodorsen V_f %.5f w_f %.5f k_f %.4f" % (t["speed_index"], t["frequency_ratio"], t["k_red"]))
print("sdeu p-k   V_f %.5f w_f %.5f k_f %.4f" % (pp["speed_index"], pp["frequency_ratio"], pp["k_red"]))
print("sdeu k     V_f %.5f w_f %.5f k_f %.4f" % (kp["speed_index"], kp["frequency_ratio"], kp["k_red"]))
ok = True
def need(name, cond):
    global ok
    print(("ok   " if cond else "FAIL ") + name)
    ok = ok and cond
need("V_f within 2 % of Theodorsen", abs(pp["speed_index"] / t["speed_index"] - 1) < 0.02)
need("w_f within 3 % of Theodorsen", abs(pp["frequency_ratio"] / t["frequency_ratio"] - 1) < 0.03)
need("p-k and k agree within 0.5 %", abs(pp["speed_index"] / kp["speed_index"] - 1) < 0.005
     and abs(pp["frequency_ratio"] / kp["frequency_ratio"] - 1) < 0.005)
need("speed index = reduced speed / sqrt(mu)", abs(pp["speed_index"] * 20 ** 0.5 - pp["reduced_speed"]) < 1e-9)
m = k["machs"]
need("the failing Mach 5 is reported, Mach 0.2 kept", m[0]["status"] == "ok" and m[1]["status"] != "ok"
     and [q["mach"] for q in k["points"]] == [0.2])
need("refinement added k_red near k_f", len(m[0]["k_red_computed"]) == 17 + 2 * m[0]["refinement_passes"] >= 19
     and abs(m[0]["speed_index_before_refinement"] / kp["speed_index"] - 1) < 0.01)
need("V-g and boundary figures", __import__("os").path.exists("pk/flutter_vg_mach0.2.png")
     and __import__("os").path.exists("pk/flutter_boundary.png"))
raise SystemExit(0 if ok else 1)
PY
if python3 compare.py; then :; else failures=$((failures + 1)); fi
[ $failures -eq 0 ]
