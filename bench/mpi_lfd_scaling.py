#!/usr/bin/env python3
"""MPI scaling of the distributed frequency-domain solve (issue 16).

    python3 bench/mpi_lfd_scaling.py [--build build] [--out bench/results] [--repeat 3]
    python3 bench/mpi_lfd_scaling.py --lann [--repeat 3]   (about 5 min on an idle 2-core machine)

Case: cases/naca0012_m05.opts (far-field vortex, the case file's lfd settings: compact Jacobian,
bfloat16 block ILU(2) in RCM order, FBiCGStab, stacked pitch and plunge), one frequency k_red 0.5.
Every lfd run reads the same one-rank steady state.
1. Strong scaling 1 -> 2 ranks on 360 x 60 and 720 x 120 cells: the lfd process's wall time (lfd.json), the runs
   alternating np 1, np 2, ... (--repeat pairs), medians; the load average is printed with them.
2. Iteration growth of block Jacobi (sdeu's block ILU on each rank's block, the case's settings)
   and ASM (overlap 1, PETSc's ILU(1) per subdomain) with 1..16 partitions on the case file's
   180 x 30 grid, oversubscribed past 2 ranks (iteration counts only).
--lann instead: the LANN wing on its paper grid (cases/lann_m082.opts, 204 800 cells), pitch at
k_red 0.204 from one one-rank steady state: strong scaling 1 -> 2 ranks (default partition, runs
alternating) and the iteration growth over 1, 2, 4, 8 partitions for the natural cut (k slabs) and
the default (j on 2 ranks, jk on more). Results: <out>/mpi_lfd_scaling_lann.md and .json.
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

from mpi_bench import GROWTH_RANKS, LANN, LANN_CUTS, ROOT, STRONG, sdeu_run, write_results

ASM = ["-lfd_pc_type", "asm", "-lfd_pc_asm_overlap", "1", "-lfd_sub_pc_type", "ilu", "-lfd_sub_pc_factor_levels", "1"]


def lfd(sdeu, np, extra, state, out, case=None, k_red="0.5"):
    os.makedirs(out, exist_ok=True)
    shutil.copy(state, os.path.join(out, "steady.state"))
    cmd = sdeu_run(sdeu, np, "lfd", ["-lfd_k_red", k_red, "-lfd_write_vtk", "0", "-lfd_write_cgns", "0"] + extra, out,
                   **({"case": case} if case else {}))
    return json.load(open(os.path.join(out, "lfd.json"))), cmd


def steady_state(sdeu, extra, out, case=None):
    sdeu_run(sdeu, 1, "steady", ["-steady_write_vtk", "0", "-steady_write_cgns", "0"] + extra, out,
             **({"case": case} if case else {}))
    return os.path.join(out, "steady.state")


def strong_rows(runs, repeat, label=None):
    """the strong-scaling table's rows of runs {np: [(lfd.json, command)]} (medians), and their records"""
    rows, md, base = [], [], None
    for np in (1, 2):
        js = [j for j, _ in runs[np]]
        wall = statistics.median(j["wall_seconds"] for j in js)
        base = base or wall
        j = js[0]
        row = {"grid": label, "ranks": np, "wall_seconds": wall, "runs": [x["wall_seconds"] for x in js],
               "iterations": j["results"][0]["linear_iterations"], "CL": j["results"][0]["CL"],
               "solver": j["solver"], "command": runs[np][0][1]}
        rows.append(row)
        md.append("| %d | %.2f (x %.2f) | %s | %d | (%.8f, %.8f) | %s |" % (
            np, wall, wall / base, ", ".join("%.2f" % x for x in row["runs"]), row["iterations"], row["CL"][0],
            row["CL"][1], row["solver"]))
    return rows, md


def lann(a, sdeu, scratch):
    """the LANN section (--lann)"""
    res = {"strong": [], "growth": []}
    state = steady_state(sdeu, [], os.path.join(scratch, "lann_state"), case=LANN)
    run = lambda np, extra, out: lfd(sdeu, np, ["-lfd_modes", "pitch"] + extra, state, os.path.join(scratch, out),
                                     case=LANN, k_red="0.204")
    runs, loads = {1: [], 2: []}, []
    for r in range(a.repeat):
        for np in (1, 2):
            loads.append(os.getloadavg()[0])
            runs[np].append(run(np, [], "lann_%d_%d" % (np, r)))
    rows, table = strong_rows(runs, a.repeat)
    res["strong"], res["load_average"] = rows, loads
    md = ["# MPI scaling of the frequency-domain solve, LANN wing (issue 16)", "",
          "`python3 bench/mpi_lfd_scaling.py --lann` (this file and mpi_lfd_scaling_lann.json), on a 2-core machine, %s." %
          time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
          "cases/lann_m082.opts (its lfd settings: compact Jacobian, FBiCGStab, bfloat16 block ILU(2) in RCM order),",
          "pitch at k_red 0.204, from one one-rank steady state; np 2: block Jacobi, the block ILU on each rank, the",
          "default cut (j). Wall time of the lfd process (lfd.json): medians of --repeat runs alternating np 1, np 2.", "",
          "## Strong scaling, 1 -> 2 ranks", "",
          "| ranks | lfd wall s (median of %d) | runs | Krylov its | C_L pitch (re, im) | solver |" % a.repeat,
          "|---|---|---|---|---|---|"] + table
    md += ["", "Command: `[mpirun -np 2] build/sdeu %s`" % rows[-1]["command"], "",
           "Load average (1 min) before each run: %s." % ", ".join("%.1f" % x for x in loads), "",
           "## Iteration growth with the number of partitions", "",
           "FBiCGStab iterations, block Jacobi with the block ILU per rank (np 1: the block ILU); partitions = ranks",
           "(oversubscribed past 2: counts only).", "", "| ranks | cut | Krylov its | C_L pitch (re, im) |", "|---|---|---|---|"]
    for np in GROWTH_RANKS:
        for name, extra in (LANN_CUTS[:1] if np == 1 else LANN_CUTS):
            j, cmd = run(np, extra, "lann_g%d_%s" % (np, name.split()[0]))
            row = {"ranks": np, "cut": name if np > 1 else "-", "iterations": j["results"][0]["linear_iterations"],
                   "CL": j["results"][0]["CL"], "command": cmd}
            res["growth"].append(row)
            md.append("| %d | %s | %d | (%.8f, %.8f) |" % (np, row["cut"], row["iterations"], row["CL"][0], row["CL"][1]))
    md += ["", "Commands: `mpirun --oversubscribe -np N build/sdeu lfd cases/lann_m082.opts -lfd_k_red 0.204"
           " -lfd_modes pitch [-grid_partition natural]`", ""]
    write_results(a.out, "mpi_lfd_scaling_lann", md, res)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "bench/results"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--lann", action="store_true", help="the LANN wing instead (mpi_lfd_scaling_lann.md)")
    a = ap.parse_args()
    sdeu = os.path.join(a.build, "sdeu")
    scratch = tempfile.mkdtemp()
    if a.lann:
        return lann(a, sdeu, scratch)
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
        rows, table = strong_rows(runs, a.repeat, label)
        res["strong"] += rows
        md += table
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
    write_results(a.out, "mpi_lfd_scaling", md, res)


if __name__ == "__main__":
    main()
