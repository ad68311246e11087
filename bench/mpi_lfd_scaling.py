#!/usr/bin/env python3
"""MPI scaling of the distributed frequency-domain solve (issue 16).

    python3 bench/mpi_lfd_scaling.py [--build build] [--out bench/results] [--repeat 3]

Case: cases/naca0012_m05.opts (far-field vortex, the case file's lfd settings: compact Jacobian,
bfloat16 block ILU(2) in RCM order, FBiCGStab, stacked pitch and plunge), one frequency k_red 0.5.
Every lfd run reads the same one-rank steady state.
1. Strong scaling 1 -> 2 ranks on 360 x 60 and 720 x 120 cells: the lfd process's wall time (lfd.json), the runs
   alternating np 1, np 2, ... (--repeat pairs), medians; the load average is printed with them.
2. Iteration growth of block Jacobi (sdeu's block ILU on each rank's block, the case's settings)
   and ASM (overlap 1, PETSc's ILU(1) per subdomain) with 1..16 partitions on the case file's
   180 x 30 grid, oversubscribed past 2 ranks (iteration counts only).
The machine is shared: wall times are disturbed by other jobs; counts are not.
Results: <out>/mpi_lfd_scaling.md and .json.
"""
import argparse
import time
import json
import os
import shutil
import statistics
import tempfile

from mpi_bench import ROOT, STRONG, sdeu_run

ASM = ["-lfd_pc_type", "asm", "-lfd_pc_asm_overlap", "1", "-lfd_sub_pc_type", "ilu", "-lfd_sub_pc_factor_levels", "1"]


def lfd(sdeu, np, extra, state, out):
    os.makedirs(out, exist_ok=True)
    shutil.copy(state, os.path.join(out, "steady.state"))
    cmd = sdeu_run(sdeu, np, "lfd", ["-lfd_k_red", "0.5", "-lfd_write_vtk", "0", "-lfd_write_cgns", "0"] + extra, out)
    return json.load(open(os.path.join(out, "lfd.json"))), cmd


def steady_state(sdeu, extra, out):
    sdeu_run(sdeu, 1, "steady", ["-steady_write_vtk", "0", "-steady_write_cgns", "0"] + extra, out)
    return os.path.join(out, "steady.state")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "bench/results"))
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    sdeu = os.path.join(a.build, "sdeu")
    scratch = tempfile.mkdtemp()
    res = {"strong": [], "growth": []}
    md = ["# MPI scaling of the frequency-domain solve (issue 16)", "",
          "`python3 bench/mpi_lfd_scaling.py` (this file and mpi_lfd_scaling.json), on a 2-core machine: runs",
          "alternate np 1, np 2; the load average before each run is given (other jobs disturb the wall times;",
          "iteration counts are exact). %s." % time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
          "Case: cases/naca0012_m05.opts (its lfd settings), pitch and plunge stacked, k_red 0.5.", ""]
    loads = []
    for label, grid in STRONG:
        state = steady_state(sdeu, grid, os.path.join(scratch, "fine" + label.split()[0]))
        runs = {1: [], 2: []}
        for r in range(a.repeat):
            for np in (1, 2):
                loads.append(os.getloadavg()[0])
                runs[np].append(lfd(sdeu, np, grid, state, os.path.join(scratch, "s%s_%d_%d" % (label.split()[0], np, r))))
        md += ["## Strong scaling, 1 -> 2 ranks, %s cells (+ wake)" % label, "",
               "| ranks | lfd wall s (median of %d) | runs | Krylov its | C_L pitch (re, im) | solver |" % a.repeat,
               "|---|---|---|---|---|---|"]
        base = None
        for np in (1, 2):
            js = [j for j, _ in runs[np]]
            wall = statistics.median(j["wall_seconds"] for j in js)
            base = base or wall
            j = js[0]
            row = {"grid": label, "ranks": np, "wall_seconds": wall, "runs": [x["wall_seconds"] for x in js],
                   "iterations": j["results"][0]["linear_iterations"], "CL": j["results"][0]["CL"],
                   "solver": j["solver"], "command": runs[np][0][1]}
            res["strong"].append(row)
            md.append("| %d | %.2f (x %.2f) | %s | %d | (%.8f, %.8f) | %s |" % (
                np, wall, wall / base, ", ".join("%.2f" % x for x in row["runs"]), row["iterations"], row["CL"][0],
                row["CL"][1], row["solver"]))
        md += ["", "Command: `[mpirun -np 2] build/sdeu %s`" % res["strong"][-2]["command"], ""]
    res["load_average"] = loads
    md += ["Load average (1 min) before each run: %s." % ", ".join("%.1f" % x for x in loads), ""]

    state = steady_state(sdeu, [], os.path.join(scratch, "coarse"))
    md += ["## Iteration growth with the number of partitions, 180 x 30 cells (+ wake)", "",
           "Krylov iterations of the stacked solve (FBiCGStab); partitions = ranks (oversubscribed past 2).", "",
           "| ranks | block Jacobi + sdeu block ILU(2) | ASM (overlap 1) + ILU(1) |", "|---|---|---|"]
    for np in (1, 2, 4, 8, 16):
        row = {"ranks": np}
        for name, extra in (("bjacobi", []), ("asm", ASM if np > 1 else [])):
            j, cmd = lfd(sdeu, np, extra, state, os.path.join(scratch, "g%d_%s" % (np, name)))
            row[name] = {"iterations": j["results"][0]["linear_iterations"], "CL": j["results"][0]["CL"],
                         "solver": j["solver"], "command": cmd}
        res["growth"].append(row)
        md.append("| %d | %d | %d |" % (np, row["bjacobi"]["iterations"], row["asm"]["iterations"]))
    md += ["", "One rank: the case's block ILU for both columns. Commands: `mpirun --oversubscribe -np N build/sdeu"
           " lfd cases/naca0012_m05.opts -lfd_k_red 0.5 [%s]`" % " ".join(ASM), ""]
    os.makedirs(a.out, exist_ok=True)
    open(os.path.join(a.out, "mpi_lfd_scaling.md"), "w").write("\n".join(md) + "\n")
    json.dump(res, open(os.path.join(a.out, "mpi_lfd_scaling.json"), "w"), indent=1)
    print("\n".join(md))


if __name__ == "__main__":
    main()
