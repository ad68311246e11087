#!/usr/bin/env bash
# `mpirun -np N sdeu flutter` (issue 16): the typical section of
# cli_flutter_theodorsen (Hodges & Pierce's) on a coarser NACA 0006 C-grid
# (80 x 16 cells), Mach 0.2 and 0.3, the k list 0, 0.3 ... 1.2 refined
# around k_f in the flutter process (-flutter_refine true: the refinement's
# lfd operator, FlowStage, runs distributed too).
#   - one rank, the states missing: the steady solves forked (np1); under
#     `mpirun -np 1` spawned instead (mp1: a forked child's MPI_Init fails);
#   - 2 ranks, the states missing: each steady solve spawned as a 2-process
#     job of the flutter job (MPI_Comm_spawn, parallel/spawned_stage.hpp),
#     the flutter ranks asleep meanwhile (np2);
#   - 3 ranks, the states computed first by `mpirun -np 3 sdeu steady -mach M
#     -output_dir DIR/mach_M` (the state-present path: nothing spawned, np3);
#   - schur on 2 ranks at Mach 0.2 against one rank;
#   - a steady stage that fails under mpirun (-steady_max_it 1): reported,
#     every Mach failed, non-zero exit, no hang (timeout).
# Tolerances: every lfd solve stops at -lfd_rtol 1e-10, so the GAFs of two
# rank counts differ by that times the conditioning (cli_mpi_lfd: ~1e-10);
# asserted like cli_mpi_lfd, 1e-7 of the largest |Q| (every k_red of the
# refined table must be there, the same list). The flutter point is located
# by bisection to 1e-6 of the speed (p-k) on these GAFs: V_f, w_f and k_f
# within 1e-5 (relative) of one rank, and the same number of refinement
# passes; schur's Newton converges to 1e-10: V_f within 1e-7.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
MPI=(mpirun --allow-run-as-root --oversubscribe)
SEC=(-flutter_a -0.2 -flutter_xalpha 0.1 -flutter_ralpha2 0.24 -flutter_omega_ratio 0.4 -flutter_mu 20 -quiet)
GRID=(-grid_airfoil naca0006 -grid_ni 80 -grid_ni_wake 12 -grid_nj 16 -farfield_vortex true
      -steady_write_vtk 0 -steady_write_cgns 0)
LFD=(-lfd_jacobian compact -lfd_ksp_type fbcgs -lfd_stack_modes true -lfd_ilu_precision half -lfd_rtol 1e-10)
FL=(-flutter_mach 0.2,0.3 -flutter_k_red 0,0.3,0.6,0.9,1.2 -flutter_refine true -flutter_speed_range 0.2,0.8
    -flutter_plots false)
expect_ok "flutter np 1, states missing (forked steady solves)" "$SDEU" flutter "${SEC[@]}" "${GRID[@]}" "${LFD[@]}" \
  "${FL[@]}" -output_dir np1
expect_ok "flutter np 2, states missing (spawned steady jobs)" timeout 600 "${MPI[@]}" -np 2 "$SDEU" flutter \
  "${SEC[@]}" "${GRID[@]}" "${LFD[@]}" "${FL[@]}" -output_dir np2
expect_ok "flutter under mpirun -np 1, state missing (spawned: a fork would inherit the job)" timeout 600 \
  "${MPI[@]}" -np 1 "$SDEU" flutter "${SEC[@]}" "${GRID[@]}" "${LFD[@]}" "${FL[@]}" -flutter_mach 0.2 -output_dir mp1
for m in 0.2 0.3; do
  expect_ok "steady np 3, Mach $m, before flutter" "${MPI[@]}" -np 3 "$SDEU" steady "${GRID[@]}" -quiet -mach $m \
    -output_dir np3/mach_$m
done
check "the spawned steady solves ran on 2 ranks (block Jacobi over MPIBAIJ)" \
  "all('mpibaij' in __import__('json').load(open('np2/mach_%s/steady.json' % m))['linear_solver'] for m in ('0.2', '0.3'))"
before=$(stat -c %Y.%s np3/mach_0.2/steady.state np3/mach_0.3/steady.state | tr "\n" " ")
sleep 1
expect_ok "flutter np 3, states present" timeout 600 "${MPI[@]}" -np 3 "$SDEU" flutter "${SEC[@]}" "${GRID[@]}" \
  "${LFD[@]}" "${FL[@]}" -output_dir np3
check "the states present: not recomputed" "'$before' == '$(stat -c %Y.%s np3/mach_0.2/steady.state np3/mach_0.3/steady.state | tr "\n" " ")'"
for d in schur1 schur2; do mkdir -p $d/mach_0.2 && cp np1/mach_0.2/steady.state $d/mach_0.2/; done
SCHUR=(-flutter_mach 0.2 -flutter_method schur -flutter_k_red 0,0.3,0.6,0.9,1.2 -flutter_speed_range 0.2,0.8
       -flutter_plots false)
expect_ok "schur np 1" "$SDEU" flutter "${SEC[@]}" "${GRID[@]}" "${LFD[@]}" "${SCHUR[@]}" -output_dir schur1
expect_ok "schur np 2" timeout 600 "${MPI[@]}" -np 2 "$SDEU" flutter "${SEC[@]}" "${GRID[@]}" "${LFD[@]}" "${SCHUR[@]}" \
  -output_dir schur2
expect_fail "a failing steady stage on 2 ranks" "steady solve needed by flutter failed" \
  timeout 300 "${MPI[@]}" -np 2 "$SDEU" flutter "${SEC[@]}" "${GRID[@]}" "${LFD[@]}" "${FL[@]}" -flutter_mach 0.2 \
  -steady_max_it 1 -output_dir bad
check "the failed Mach reported in flutter.json" \
  "'failed' in __import__('json').load(open('bad/flutter.json'))['machs'][0]['status']"
cat > check.py <<'PY'
import json, sys
def gaf(path):
    rows = [l.split() for l in open(path) if not l.startswith("#")]
    return {(float(r[0]), int(r[1]), int(r[2])): complex(float(r[3]), float(r[4])) for r in rows}
def point(d):
    return json.load(open(d + "/flutter.json"))
ok = True
def need(name, cond):
    global ok
    print(("ok   " if cond else "FAIL ") + name)
    ok = ok and cond
one = point("np1")
for d in ("np2", "np3", "mp1"):
    j = point(d)
    for m1, m in zip(one["machs"], j["machs"]):
        mach = m1["mach"]
        p1 = [p for p in one["points"] if p["mach"] == mach][0]
        p = [p for p in j["points"] if p["mach"] == mach][0]
        dv = max(abs(p[k] / p1[k] - 1) for k in ("speed_index", "frequency_ratio", "k_red"))
        g1, g = gaf("np1/mach_%g/lfd_gaf.txt" % mach), gaf("%s/mach_%g/lfd_gaf.txt" % (d, mach))
        same = sorted(g1) == sorted(g)
        dg = max(abs(g1[k] - g[k]) for k in g1) / max(abs(v) for v in g1.values()) if same else 1.0
        print("  %s Mach %g: V_f %.7f (one rank %.7f), w_f %.7f, k_f %.5f: %.1e; GAF (%d entries) %.1e of one rank"
              % (d, mach, p["speed_index"], p1["speed_index"], p["frequency_ratio"], p["k_red"], dv, len(g), dg))
        need("%s Mach %g: V_f, w_f, k_f within 1e-5 of one rank" % (d, mach), m["status"] == "ok" and dv <= 1e-5)
        need("%s Mach %g: the same refined k list, GAFs within 1e-7" % (d, mach), same and dg <= 1e-7)
        need("%s Mach %g: as many refinement passes" % (d, mach),
             m.get("refinement_passes") == m1.get("refinement_passes"))
s1, s2 = point("schur1")["points"][0], point("schur2")["points"][0]
ds = abs(s2["speed_index"] / s1["speed_index"] - 1)
print("  schur V_f %.9f (np 2) against %.9f (np 1): %.1e" % (s2["speed_index"], s1["speed_index"], ds))
need("schur on 2 ranks: V_f within 1e-7 of one rank", ds <= 1e-7)
sys.exit(0 if ok else 1)
PY
if python3 check.py; then echo "ok   flutter on 2 and 3 ranks as on one"; else echo "FAIL flutter across rank counts"; failures=$((failures + 1)); fi
finish
