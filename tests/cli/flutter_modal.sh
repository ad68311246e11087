#!/usr/bin/env bash
# `sdeu flutter -flutter_structure FILE` (solvers/flutter_structure_file.hpp):
#  * the typical section written as a modal model (plunge per chord, pitch,
#    masses per m c^2, the same mu) through the whole command: the same
#    flutter point as the section options, on the same flow (NACA 0006,
#    120 x 24, Mach 0.2; the same GAFs, so agreement to the bisection
#    tolerance, asserted 1e-5);
#  * the rectangular wing case (cases/wing_modal: bending and torsion as
#    file: surface modes on a coarse C-H grid): it flutters, p-k and schur
#    agree within 0.5 %, and flutter.json carries the modal structure.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
SEC="-flutter_a -0.2 -flutter_xalpha 0.1 -flutter_ralpha2 0.24 -flutter_omega_ratio 0.4 -flutter_mu 20"
GRID="-grid_airfoil naca0006 -grid_ni 120 -grid_ni_wake 16 -grid_nj 24 -farfield_vortex true"
LFD="-lfd_jacobian compact -lfd_ksp_type fbcgs -lfd_stack_modes true -lfd_ilu_precision half"
RUN="$SDEU flutter $GRID $LFD -mach 0.2 -flutter_speed_range 0.2,0.8 -flutter_plots false -quiet
  -flutter_k_red 0,0.2,0.4,0.6,0.8,1.2"
cat > section.modes <<'M'
# Hodges & Pierce's section as a modal model: x_alpha = 0.1, r_alpha^2 = 0.24, w_h/w_alpha = 0.4
mu 20
mode plunge 1 0.4 0 plunge
mode pitch 0.06 1 0 pitch
coupling plunge pitch -0.05
M
printf 'mu 20\nmod x 1 1 0 plunge\n' > section.bad
fails_within "a bad structure file, before any solve" 5 "section.bad:2: unknown keyword mod" \
  $RUN -flutter_structure section.bad -output_dir bad
expect_ok "the section" $RUN $SEC -output_dir sec
# the elastic axis x/c = (1 + a)/2 = 0.4 as the lfd's pitch and moment axis
expect_ok "the section as a modal model" $RUN -flutter_structure section.modes -pitch_axis 0.4 -moment_axis 0.4 \
  -output_dir modal
cp "$SRC"/cases/wing_modal/{rect.wing,wing.modes,bending.txt,torsion.txt} .
WING=$(grep -v '^#' "$SRC/cases/wing_modal/wing_modal.opts" | sed 's|cases/wing_modal/||' | tr '\n' ' ')
expect_ok "the wing, p-k" "$SDEU" flutter $WING -output_dir wing -flutter_plots false -quiet
cp wing/flutter.json wing_pk.json
expect_ok "the wing, schur" "$SDEU" flutter $WING -output_dir wing -flutter_plots false -quiet -flutter_method schur
cat > compare.py <<'PY'
import json
a, b = json.load(open("sec/flutter.json"))["points"][0], json.load(open("modal/flutter.json"))["points"][0]
print("section V_f %.7f w_f %.7f; as modes V_f %.7f w_f %.7f" % (a["speed_index"], a["frequency_ratio"],
      b["speed_index"], b["frequency_ratio"]))
ok = True
def need(name, cond):
    global ok
    print(("ok   " if cond else "FAIL ") + name)
    ok = ok and cond
need("the section and its modal form agree to 1e-5", abs(b["speed_index"] / a["speed_index"] - 1) < 1e-5
     and abs(b["frequency_ratio"] / a["frequency_ratio"] - 1) < 1e-5)
wp, ws = json.load(open("wing_pk.json")), json.load(open("wing/flutter.json"))
p, s = wp["points"][0], ws["points"][0]
print("wing: p-k V_f %.6f w_f %.6f k_f %.5f; schur V_f %.6f w_f %.6f k_f %.5f" % (p["speed_index"],
      p["frequency_ratio"], p["k_red"], s["speed_index"], s["frequency_ratio"], s["k_red"]))
need("wing: p-k and schur agree within 0.5 %", abs(p["speed_index"] / s["speed_index"] - 1) < 5e-3
     and abs(p["frequency_ratio"] / s["frequency_ratio"] - 1) < 5e-3)
st = wp["structure"]
need("wing: the modal structure in flutter.json", [m["name"] for m in st["modes"]] == ["bending", "torsion"]
     and st["mu"] == 10 and len(wp["machs"][0]["branches"]) == 2)
w = st["frequencies_in_vacuum"]
need("wing: flutter between the coupled frequencies in vacuum (%.3f, %.3f)" % tuple(w), w[0] < p["frequency_ratio"] < w[1])
raise SystemExit(0 if ok else 1)
PY
if python3 compare.py; then :; else failures=$((failures + 1)); fi
[ $failures -eq 0 ]
