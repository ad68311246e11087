#!/usr/bin/env bash
# sdeu lfd and sdeu run distributed over MPI ranks (issue 16), NACA 0012 at
# Mach 0.6, α 2°, pitch and plunge at k_red 0.2 and 0.5 on a coarse C-grid
# (48 × 12 cells: seconds). Every run reads the same one-rank steady state.
#   - C_L, C_M (complex) and the GAF file on 2 and 3 ranks (3: an uneven
#     split), with the default block Jacobi (sdeu's block ILU on each rank's
#     diagonal block) and with ASM (overlap 1, PETSc's ILU(1) per subdomain),
#     within 1e-7 of one rank, relative to the largest |value|: each solve
#     stops at ‖b − A q̃‖/‖b‖ ≤ -lfd_rtol 1e-10, so the loads of two runs
#     differ by the solver tolerance times the conditioning (measured below
#     ~1e-9), while a wrong coupling across a cut shows at 1e-3 and more;
#   - the stacked modes (-lfd_stack_modes) on 2 ranks, and the c_p files;
#   - the single-precision operator on 2 ranks (-lfd_operator_precision
#     single: with the block ILU J in double is not kept, J as float plus its
#     bfloat16 residue gives each rank's true residual through its ghosts):
#     at rtol 1e-10, below float's rounding, J in double restored on every
#     rank (from float plus residue) and the loads within 1e-7 of one rank;
#     at rtol 1e-5 within 1e-4, with no restore;
#   - sdeu run -run_mpiexec "mpirun -np 2": steady and lfd on 2 ranks, the
#     report on one process, end with summary.txt, the loads within 1e-4 of
#     one rank (default rtol 1e-5); `mpirun sdeu run` is refused, naming it
#     (OpenMPI starts a rank once; run's stages are separate MPI programs);
#   - a missing steady state under mpirun: the steady solve runs first as a
#     job of as many processes, spawned by the lfd job (spawn2), whose loads
#     are those of one rank within 1e-7 as well.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
MPI=(mpirun --allow-run-as-root --oversubscribe)
CASE=(-grid_airfoil naca0012 -grid_ni_airfoil 32 -grid_ni_wake 8 -grid_nj 12 -mach 0.6 -alpha 2 -quiet
      -steady_write_vtk 0 -steady_write_cgns 0)
LFD=(-lfd_k_red 0.2,0.5 -lfd_modes pitch,plunge -lfd_rtol 1e-10 -lfd_write_vtk 0 -lfd_write_cgns 0)
ASM=(-lfd_pc_type asm -lfd_pc_asm_overlap 1 -lfd_sub_pc_type ilu -lfd_sub_pc_factor_levels 1)
expect_ok "steady, np 1" "$SDEU" steady "${CASE[@]}" -output_dir np1
for d in np2 np3 asm2 asm3 stack2 single2 float2; do mkdir -p $d && cp np1/steady.state $d/; done
expect_ok "lfd np 1" "$SDEU" lfd "${CASE[@]}" "${LFD[@]}" -output_dir np1
expect_ok "lfd np 2, block Jacobi" "${MPI[@]}" -np 2 "$SDEU" lfd "${CASE[@]}" "${LFD[@]}" -output_dir np2
expect_ok "lfd np 3, block Jacobi" "${MPI[@]}" -np 3 "$SDEU" lfd "${CASE[@]}" "${LFD[@]}" -output_dir np3
expect_ok "lfd np 2, ASM" "${MPI[@]}" -np 2 "$SDEU" lfd "${CASE[@]}" "${LFD[@]}" "${ASM[@]}" -output_dir asm2
expect_ok "lfd np 3, ASM" "${MPI[@]}" -np 3 "$SDEU" lfd "${CASE[@]}" "${LFD[@]}" "${ASM[@]}" -output_dir asm3
expect_ok "lfd np 2, stacked modes" "${MPI[@]}" -np 2 "$SDEU" lfd "${CASE[@]}" "${LFD[@]}" -lfd_stack_modes 1 \
  -output_dir stack2
expect_ok "lfd np 2, single-precision operator" "${MPI[@]}" -np 2 "$SDEU" lfd "${CASE[@]}" "${LFD[@]}" \
  -lfd_operator_precision single -output_dir single2
expect_ok "lfd np 2, single-precision operator, rtol 1e-5" "${MPI[@]}" -np 2 "$SDEU" lfd "${CASE[@]}" "${LFD[@]}" \
  -lfd_operator_precision single -lfd_rtol 1e-5 -output_dir float2
expect_ok "lfd np 2 without a steady state (the steady solve spawned on 2 processes)" \
  "${MPI[@]}" -np 2 "$SDEU" lfd "${CASE[@]}" "${LFD[@]}" -output_dir spawn2
expect_ok "run, stages on 2 ranks" "$SDEU" run "${CASE[@]}" -lfd_k_red 0.2,0.5 -lfd_modes pitch,plunge -output_dir run2 \
  -run_mpiexec "${MPI[*]} -np 2"
expect_fail "run under mpirun" "give the launcher to run instead" "${MPI[@]}" -np 2 "$SDEU" run "${CASE[@]}" -output_dir run2
cat > check.py <<'PY'
import csv, json, sys
def loads(d):
    j = json.load(open(d + "/lfd.json"))
    return j, [complex(*r[k]) for r in j["results"] for k in ("CL", "CM")]
def gaf(d):
    return [complex(float(w[3]), float(w[4])) for w in (l.split() for l in open(d + "/lfd_gaf.txt")) if w[0] != "#"]
def cp(d):
    out = []
    for m in ("pitch", "plunge"):
        for k in ("0.2", "0.5"):
            rows = list(csv.reader(l for l in open("%s/lfd_cp_%s_k%s.csv" % (d, m, k)) if not l.startswith("#")))
            out += [complex(float(r[3]), float(r[4])) for r in rows[1:]]
    return out
def dev(a, b):
    assert len(a) == len(b) and len(a) > 0, (len(a), len(b))
    return max(abs(x - y) for x, y in zip(a, b)) / max(abs(x) for x in a)
ok = True
one, L1 = loads("np1")
G1, C1 = gaf("np1"), cp("np1")
print("  np1: %s; C_L pitch k 0.2 %s, %d iterations"
      % (one["solver"], one["results"][0]["CL"], sum(r["linear_iterations"] for r in one["results"])))
for d, tol in (("np2", 1e-7), ("np3", 1e-7), ("asm2", 1e-7), ("asm3", 1e-7), ("stack2", 1e-7), ("single2", 1e-7), ("float2", 1e-4), ("spawn2", 1e-7), ("run2", 1e-4)):
    j, L = loads(d)
    e = (dev(L1, L), dev(G1, gaf(d)), dev(C1, cp(d)))
    its = sum(r["linear_iterations"] for r in j["results"])
    print("  %-6s %d ranks: C_L, C_M %.1e, GAF %.1e, c_p %.1e of one rank (tolerance %.0e), %d iterations, %s"
          % (d, j["ranks"], e[0], e[1], e[2], tol, its, j["solver"]))
    ok = ok and max(e) <= tol and j["ranks"] == int(d[-1])
fell = [r["operator_fallback_to_double"] for r in loads("float2")[0]["results"]]
print("  float2: J in double restored %s (none expected at rtol 1e-5)" % fell)
ok = ok and not any(fell)
fell = [r["operator_fallback_to_double"] for r in loads("single2")[0]["results"]]
print("  single2: J in double restored %s (expected at rtol 1e-10, below float's rounding)" % fell)
ok = ok and any(fell)
sys.exit(0 if ok else 1)
PY
if python3 check.py; then echo "ok   lfd loads, GAF and c_p on 2 and 3 ranks within 1e-7 of one rank"
else echo "FAIL lfd across rank counts"; failures=$((failures + 1)); fi
check "run on 2 ranks wrote the summary" "'lfd' in open('run2/summary.txt').read().lower()"
finish
