#!/usr/bin/env bash
# sdeu unsteady distributed over MPI ranks (issue 16): the forced pitch
# oscillation (0.5°, k 0.2, 8 steps: BDF1 then 7 BDF2 steps) of the NACA 0012
# at Mach 0.6, α 2°, on the coarse C-grid of mpi_steady.sh (48 × 12 cells):
#   - the C_L, C_D, C_M histories and the last period's wall c_p (gathered
#     over the ranks) on 2 and 3 ranks (3: an uneven split) within 1e-8 of one
#     rank. Why 1e-8 holds: every inner Newton solve goes to ‖R*‖/‖R*0‖
#     1e-11 (-unsteady_inner_rtol), so the ranks' different preconditioners
#     (ILU(1) on one rank, block Jacobi + ILU(1) per rank) leave differences
#     of that order times the loads' sensitivity, far below 1e-8; a wrong
#     ghost exchange, load sum or grid flux moves C_L by 1e-4 or more;
#   - the steady start from a state another rank count wrote (np 1's state
#     read by np 2 and np 3, np 3's read by np 1: the state file is in the
#     global order whatever the rank count);
#   - ASM with ILU per rank from options (-unsteady_pc_type asm -unsteady_sub_pc_type ilu);
#   - the lagged factor reuse per rank: as many factorizations as on one rank;
#   - the aeroelastic free response (Isogai's section, the far-field vortex
#     summed over ranks; the structure integrated on every rank with the
#     summed loads): h, α, C_up, C_M and the fitted growth rate and
#     frequency within 1e-8 on 2 ranks;
#   - the 3D path (the LANN wing on a coarse C-H grid, 4 steps, inner Newton to 1e-10) on 2 ranks, within 1e-8;
#   - a missing steady state under mpirun: the steady solve runs first, a job
#     of 2 processes spawned by the unsteady job, then the time domain.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
MPI=(mpirun --allow-run-as-root --oversubscribe)
CASE=(-grid_airfoil naca0012 -grid_ni_airfoil 32 -grid_ni_wake 8 -grid_nj 12 -mach 0.6 -alpha 2 -quiet)
STEADY=(-steady_rtol 1e-13 -steady_write_vtk 0 -steady_write_cgns 0)
TD=(-unsteady_mode pitch -unsteady_k_red 0.2 -unsteady_amplitude 0.5 -unsteady_periods 1 -unsteady_steps_per_period 8
    -unsteady_inner_rtol 1e-11)
expect_ok "steady np 1" "$SDEU" steady "${CASE[@]}" "${STEADY[@]}" -output_dir s1
expect_ok "steady np 3" "${MPI[@]}" -np 3 "$SDEU" steady "${CASE[@]}" "${STEADY[@]}" -output_dir s3
for d in u1 u2 u3 asm; do mkdir -p $d && cp s1/steady.state $d/; done
mkdir -p u1x && cp s3/steady.state u1x/
expect_ok "unsteady np 1" "$SDEU" unsteady "${CASE[@]}" "${TD[@]}" -output_dir u1
expect_ok "unsteady np 2 from np 1's state" "${MPI[@]}" -np 2 "$SDEU" unsteady "${CASE[@]}" "${TD[@]}" -output_dir u2
expect_ok "unsteady np 3 from np 1's state" "${MPI[@]}" -np 3 "$SDEU" unsteady "${CASE[@]}" "${TD[@]}" -output_dir u3
expect_ok "unsteady np 1 from np 3's state" "$SDEU" unsteady "${CASE[@]}" "${TD[@]}" -output_dir u1x
expect_ok "unsteady np 2, ASM" "${MPI[@]}" -np 2 "$SDEU" unsteady "${CASE[@]}" "${TD[@]}" -output_dir asm \
  -unsteady_pc_type asm -unsteady_pc_asm_overlap 1 -unsteady_sub_pc_type ilu -unsteady_sub_pc_factor_levels 1

# the aeroelastic free response, 8 steps of 2π/ω_α
AECASE=("$SRC/cases/isogai_a.opts" -grid_ni 80 -grid_ni_wake 10 -grid_nj 12 -grid_le_spacing 0.012 -grid_te_spacing 0.012
        -grid_band_spacing 0.024 -grid_wall_spacing 0.012 -mach 0.6 -quiet)
AE=(-unsteady_aeroelastic true -unsteady_initial_pitch 0.5 -unsteady_speed_index 1 -unsteady_periods 1
    -unsteady_steps_per_period 8 -unsteady_fit_start 0.25 -unsteady_inner_rtol 1e-11 -unsteady_coupling_tol 1e-11)
expect_ok "aeroelastic steady" "$SDEU" steady "${AECASE[@]}" "${STEADY[@]}" -output_dir a1
mkdir -p a2 && cp a1/steady.state a2/
expect_ok "aeroelastic np 1" "$SDEU" unsteady "${AECASE[@]}" "${AE[@]}" -output_dir a1
expect_ok "aeroelastic np 2" "${MPI[@]}" -np 2 "$SDEU" unsteady "${AECASE[@]}" "${AE[@]}" -output_dir a2

# 3D: the LANN wing (Mach 0.82) on a coarse C-H grid (3200 cells), pitch 0.25° at k 0.204, 4 steps
LANN=("$SRC/cases/lann_m082.opts" -grid_ni 40 -grid_ni_wake 8 -grid_nj 8 -grid_nk 10 -grid_nk_wing 6 -grid_root_spacing 0.1
      -grid_tip_spacing 0.05 -grid_wall_spacing 0.01 -grid_le_spacing 0.02 -grid_te_spacing 0.02 -quiet)
LTD=(-unsteady_amplitude 0.25 -unsteady_steps_per_period 4 -unsteady_periods 1 -unsteady_inner_rtol 1e-10)
expect_ok "3D steady" "$SDEU" steady "${LANN[@]}" "${STEADY[@]}" -output_dir e1
mkdir -p e2 && cp e1/steady.state e2/
expect_ok "3D unsteady np 1" "$SDEU" unsteady "${LANN[@]}" "${LTD[@]}" -output_dir e1
expect_ok "3D unsteady np 2" "${MPI[@]}" -np 2 "$SDEU" unsteady "${LANN[@]}" "${LTD[@]}" -output_dir e2

expect_ok "missing state on 2 ranks: the steady solve spawned on 2 processes first" \
  "${MPI[@]}" -np 2 "$SDEU" unsteady "${CASE[@]}" "${TD[@]}" -output_dir spawn2
check "the spawned steady state and the time domain on 2 ranks" \
  "__import__('os').path.exists('spawn2/steady.state') and __import__('json').load(open('spawn2/unsteady.json'))['unconverged_steps'] == 0"

cat > check.py <<'PY'
import csv, json, sys
def table(path):
    rows = [r for r in csv.reader(l for l in open(path) if not l.startswith("#"))]
    return rows[0], [[float(v) for v in r] for r in rows[1:]]
def deviation(a, b, cols):
    (ha, ra), (hb, rb) = table(a), table(b)
    if len(ra) != len(rb) or not ra: return float("inf")
    idx = [ha.index(c) for c in cols]
    return max(abs(x[i] - y[i]) for x, y in zip(ra, rb) for i in idx)
ok = True
for d, ref in (("u2", "u1"), ("u3", "u1"), ("u1x", "u1"), ("asm", "u1"), ("e2", "e1")):
    tag = "unsteady_pitch_k0.204" if d == "e2" else "unsteady_pitch_k0.2"
    dh = deviation(f"{d}/{tag}_history.csv", f"{ref}/{tag}_history.csv", ("CL", "CD", "CM"))
    dc = deviation(f"{d}/{tag}_cp.csv", f"{ref}/{tag}_cp.csv", ("x", "cp_mean", "cp_re", "cp_im"))
    j, r = json.load(open(f"{d}/unsteady.json")), json.load(open(f"{ref}/unsteady.json"))
    # the first harmonics and means in full precision (the CSV files carry 12 digits)
    dj = max(max(abs(complex(*j[k]) - complex(*r[k])) for k in ("CL", "CM")),
             max(abs(j[k] - r[k]) for k in ("CL_mean", "CM_mean")))
    print("  %-4s C_L, C_D, C_M history: max deviation from %s %.1e (12-digit CSV); c_p %.1e; C_L1, C_M1, means %.1e; "
          "%d Newton, %d Krylov, %d factorizations (%s: %d, %d, %d)"
          % (d, ref, dh, dc, dj, j["newton_iterations"], j["linear_iterations"], j["pc_setups"], ref,
             r["newton_iterations"], r["linear_iterations"], r["pc_setups"]))
    ok = ok and dh <= 1e-8 and dc <= 1e-8 and dj <= 1e-8 and j["unconverged_steps"] == 0
    if d in ("u2", "u3", "e2"): ok = ok and j["pc_setups"] == r["pc_setups"]
da = deviation("a2/unsteady_aeroelastic_history.csv", "a1/unsteady_aeroelastic_history.csv",
               ("h_over_b", "alpha_deg", "C_up", "C_M"))
ra, rb = (json.load(open(d + "/unsteady.json"))["response"] for d in ("a1", "a2"))
dr = max(abs(ra[k] - rb[k]) for k in ("growth_rate", "frequency_ratio"))
print("  aeroelastic np 2: h/b, alpha (deg), C_up, C_M: max deviation from np 1 %.1e (12-digit CSV); "
      "the fitted growth rate and frequency (%.6f, %.6f) %.1e" % (da, ra["growth_rate"], ra["frequency_ratio"], dr))
ok = ok and da <= 1e-8 and dr <= 1e-8
sys.exit(0 if ok else 1)
PY
if python3 check.py; then echo "ok   histories and c_p on 2 and 3 ranks within 1e-8 of one rank, restarts across rank counts"
else echo "FAIL histories across rank counts"; failures=$((failures + 1)); fi
finish
