#!/usr/bin/env python3
"""MPI scaling of the distributed steady solve (issue 16).

    python3 bench/mpi_scaling.py [--build build] [--out bench/results] [--repeat 3]
    python3 bench/mpi_scaling.py --lann [--repeat 2]     (about 10 min on an idle 2-core machine)

1. Strong scaling 1 -> 2 ranks: NACA 0012 (cases/naca0012_m05.opts, far-field vortex on) at
   Mach 0.5, alpha 2 deg on 360 x 60 cells, median wall time of --repeat runs each, with the
   parts of steady.json (residual, Jacobian assembly, PC set-up, Krylov solve).
2. Iteration growth of block Jacobi (ILU(1) per block) and ASM (overlap 1, ILU(1) per block)
   with the number of partitions, 1..16 ranks oversubscribed on this machine (iteration counts
   only: the times of oversubscribed runs mean nothing), on the case file's 180 x 30 grid.
   Also the halo: the most ghost cells of a rank against its owned cells.
--lann instead: the LANN wing on its paper grid (cases/lann_m082.opts, 204 800 cells): strong
scaling 1 -> 2 ranks (default partition and preconditioner, runs alternating), and the iteration
growth over 1, 2, 4, 8 partitions for today's natural cut (k slabs) and the default (j on 2 ranks,
jk on more, mesh/partition.hpp). Results: <out>/mpi_scaling_lann.md and .json.
The machine is shared: wall times are disturbed by other jobs (medians); counts are not.
Results: <out>/mpi_scaling.md and .json.
"""
import argparse
import time
import json
import os
import statistics
import tempfile

from mpi_bench import GROWTH_RANKS, LANN, LANN_CUTS, ROOT, STRONG, sdeu_run, write_results


def steady(sdeu, np, extra, out):
    cmd = sdeu_run(sdeu, np, "steady", ["-mach", "0.5", "-alpha", "2", "-steady_write_vtk", "0", "-steady_write_cgns", "0"]
                   + extra, out)
    return json.load(open(os.path.join(out, "steady.json"))), cmd


def lann_steady(sdeu, np, extra, out):
    cmd = sdeu_run(sdeu, np, "steady", ["-steady_write_vtk", "0", "-steady_write_cgns", "0"] + extra, out, case=LANN)
    return json.load(open(os.path.join(out, "steady.json"))), cmd


def alternate(a, run, loads):
    """--repeat runs of run(np, r) alternating np 1, np 2 (the load average before each in loads)"""
    runs = {1: [], 2: []}
    for r in range(a.repeat):
        for np in (1, 2):
            loads.append(os.getloadavg()[0])
            runs[np].append(run(np, r))
    return runs


def strong_row(np, runs_np, base, label=None):
    """the medians of one rank count's runs [(steady.json, command)]: its record and med(part)"""
    js = [j for j, _ in runs_np]
    wall = statistics.median(j["wall_seconds"] for j in js)
    j = js[0]
    row = {"grid": label, "ranks": np, "wall_seconds": wall, "runs": [x["wall_seconds"] for x in js],
           "newton": j["nonlinear_iterations"], "linear": j["linear_iterations"], "CL": j["CL"],
           "command": runs_np[0][1], "x": wall / (base or wall)}
    return row, lambda k: statistics.median(x["seconds"][k] for x in js)


def lann(a, sdeu, scratch):
    """the LANN section (--lann): strong scaling 1 -> 2 ranks, iteration growth per cut"""
    res = {"strong": [], "growth": []}
    md = ["# MPI scaling of the steady solve, LANN wing (issue 16)", "",
          "`python3 bench/mpi_scaling.py --lann` (this file and mpi_scaling_lann.json), on a 2-core machine, %s." %
          time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
          "cases/lann_m082.opts: C-H grid 160 x 32 x 40 = 204 800 cells, Mach 0.82, alpha 0.6 deg; Newton-GMRES,",
          "np 1: ILU(1); np 2: block Jacobi, ILU(1) per rank, the default cut (j: the inner 16 j rings on",
          "rank 0, the outer 16 on rank 1). Wall times: medians of --repeat runs alternating np 1, np 2 (the load",
          "average before each run is given); iteration counts are exact.", "",
          "## Strong scaling, 1 -> 2 ranks", "",
          "| ranks | wall s (median of %d) | runs | Newton | GMRES its | assembly s | PC set-up s | KSP s | ms / GMRES it | C_L |" % a.repeat,
          "|---|---|---|---|---|---|---|---|---|---|"]
    loads = []
    runs = alternate(a, lambda np, r: lann_steady(sdeu, np, [], os.path.join(scratch, "lann_%d_%d" % (np, r))), loads)
    base = None
    for np in (1, 2):
        row, med = strong_row(np, runs[np], base)
        base = base or row["wall_seconds"]
        res["strong"].append(row)
        md.append("| %d | %.2f (x %.2f) | %s | %d | %d | %.2f | %.2f | %.2f | %.1f | %.10f |" % (
            np, row["wall_seconds"], row["x"], ", ".join("%.2f" % x for x in row["runs"]), row["newton"], row["linear"],
            med("jacobian_assembly"), med("pc_setup"), med("ksp_solve"), 1e3 * med("ksp_solve") / row["linear"], row["CL"]))
    res["load_average"] = loads
    md += ["", "Command: `[mpirun -np 2] build/sdeu %s`" % res["strong"][-1]["command"], "",
           "Load average (1 min) before each run: %s." % ", ".join("%.1f" % x for x in loads), "",
           "## Iteration growth with the number of partitions", "",
           "Block Jacobi with ILU(1) per rank (np 1: ILU(1)), partitions = ranks (oversubscribed past 2: counts",
           "only); fine-grid Newton steps and GMRES iterations (the coarse grids of the sequencing in brackets);",
           "halo = most ghost cells of a rank, owned = most owned cells of a rank.", "",
           "| ranks | cut | owned | halo | Newton | GMRES (coarse) |", "|---|---|---|---|---|---|"]
    for np in GROWTH_RANKS:
        for name, extra in (LANN_CUTS[:1] if np == 1 else LANN_CUTS):
            j, cmd = lann_steady(sdeu, np, extra, os.path.join(scratch, "lann_g%d_%s" % (np, name.split()[0])))
            coarse = sum(c["linear_iterations"] for c in j["coarse_grids"])
            mpi = j.get("mpi", {"max_owned_cells": j.get("cells", 0), "max_ghost_cells": 0})
            row = {"ranks": np, "cut": name if np > 1 else "-", "newton": j["nonlinear_iterations"],
                   "linear": j["linear_iterations"], "coarse_linear": coarse, "CL": j["CL"], "command": cmd,
                   "owned": mpi["max_owned_cells"], "halo": mpi["max_ghost_cells"]}
            res["growth"].append(row)
            md.append("| %d | %s | %d | %d | %d | %d (%d) |" % (np, row["cut"], row["owned"], row["halo"], row["newton"],
                                                              row["linear"], coarse))
    md += ["", "Commands: `mpirun --oversubscribe -np N build/sdeu steady cases/lann_m082.opts -steady_write_vtk 0"
           " -steady_write_cgns 0 [-grid_partition natural]`", ""]
    write_results(a.out, "mpi_scaling_lann", md, res)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "bench/results"))
    ap.add_argument("--repeat", type=int, default=None, help="runs per rank count (default 3; --lann 2)")
    ap.add_argument("--lann", action="store_true", help="the LANN wing instead (mpi_scaling_lann.md)")
    a = ap.parse_args()
    a.repeat = a.repeat or (2 if a.lann else 3)
    sdeu = os.path.join(a.build, "sdeu")
    scratch = tempfile.mkdtemp()
    if a.lann:
        return lann(a, sdeu, scratch)
    res = {"strong": [], "growth": []}
    md = ["# MPI scaling of the steady solve (issue 16)", "",
          "`python3 bench/mpi_scaling.py` (this file and mpi_scaling.json), on a 2-core machine, %s: wall" % time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
          "times are medians (other jobs disturb them: the load average is given); iteration counts are exact.", ""]
    loads = []
    for label, grid in STRONG:
        md += ["## Strong scaling, 1 -> 2 ranks, %s cells" % label, "",
               "NACA 0012, Mach 0.5, alpha 2 deg, far-field vortex, %s cells (+ wake), grid sequencing" % label,
               "from the case file; np 1: GMRES + ILU(1), np 2: GMRES + block Jacobi (ILU(1) per rank); runs alternate np 1, np 2.", "",
               "| ranks | wall s (median of %d) | runs | Newton | GMRES its | residual s | assembly s | PC set-up s | KSP s | C_L |" % a.repeat,
               "|---|---|---|---|---|---|---|---|---|---|"]
        tag = label.split()[0]
        runs = alternate(a, lambda np, r: steady(sdeu, np, grid, os.path.join(scratch, "s%s_%d_%d" % (tag, np, r))), loads)
        base = None
        for np in (1, 2):
            row, med = strong_row(np, runs[np], base, label)
            base = base or row["wall_seconds"]
            res["strong"].append(row)
            md.append("| %d | %.2f (x %.2f) | %s | %d | %d | %.2f | %.2f | %.2f | %.2f | %.10f |" % (
                np, row["wall_seconds"], row["x"], ", ".join("%.2f" % x for x in row["runs"]), row["newton"],
                row["linear"], med("residual"), med("jacobian_assembly"), med("pc_setup"), med("ksp_solve"), row["CL"]))
        md += ["", "Command: `[mpirun -np 2] build/sdeu %s`" % res["strong"][-2]["command"].replace(os.path.join(ROOT, ""), ""), ""]
    res["load_average"] = loads
    md += ["Load average (1 min) before each run: %s." % ", ".join("%.1f" % x for x in loads), ""]
    md += ["## Iteration growth with the number of partitions", "",
           "The case file's 180 x 30 grid, Mach 0.5, alpha 2 deg; partitions = ranks (oversubscribed past 2);",
           "Newton steps and GMRES iterations of the fine grid (the coarse grids of the sequencing start in",
           "brackets); halo = most ghost cells of a rank, owned = most owned cells of a rank.", "",
           "| ranks | owned | halo | halo/owned | bjacobi Newton | bjacobi GMRES (coarse) | asm Newton | asm GMRES (coarse) |",
           "|---|---|---|---|---|---|---|---|"]
    for np in (1, 2, 4, 8, 16):
        row = {"ranks": np}
        cells = []
        for name, extra in (("bjacobi", []), ("asm", ["-steady_pc_type", "asm", "-steady_pc_asm_overlap", "1",
                                                      "-steady_sub_pc_type", "ilu", "-steady_sub_pc_factor_levels", "1"])):
            if np == 1 and name == "asm":
                extra = []  # one rank: ILU(1) itself for both
            j, cmd = steady(sdeu, np, extra, os.path.join(scratch, "g%d_%s" % (np, name)))
            coarse = sum(c["linear_iterations"] for c in j["coarse_grids"])
            row[name] = {"newton": j["nonlinear_iterations"], "linear": j["linear_iterations"], "coarse_linear": coarse,
                         "CL": j["CL"], "command": cmd}
            cells += ["%d" % j["nonlinear_iterations"], "%d (%d)" % (j["linear_iterations"], coarse)]
            row["owned"], row["halo"] = j["mpi"]["max_owned_cells"], j["mpi"]["max_ghost_cells"]
        res["growth"].append(row)
        md.append("| %d | %d | %d | %.3f | %s |" % (np, row["owned"], row["halo"], row["halo"] / row["owned"],
                                                   " | ".join(cells)))
    md += ["", "Commands: `mpirun --oversubscribe -np N build/sdeu steady cases/naca0012_m05.opts -mach 0.5 -alpha 2"
           " [-steady_pc_type asm -steady_pc_asm_overlap 1 -steady_sub_pc_type ilu -steady_sub_pc_factor_levels 1]`", ""]
    write_results(a.out, "mpi_scaling", md, res)


if __name__ == "__main__":
    main()
