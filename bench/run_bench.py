#!/usr/bin/env python3
"""sdeu benchmarks: every ratio measured side by side in one run on this machine.

    python3 bench/run_bench.py [--build build] [--out bench/results] [--sections steady,lfd,timedomain,core]

Sections
  core        residual and Jacobian cost per cell, 2D and 3D paths (bench_core_residual)
  steady      NACA 0012, Mach 0.8, alpha 1.25 deg, 180 x 30: Newton-Krylov to the round-off
              floor; exact vs first-order preconditioning matrix, ILU(0/1/2), natural vs RCM
              ordering, AIJ vs BAIJ, ILU vs direct LU (UMFPACK, MUMPS)
  lfd         the three paper cases on the paper grids: steady solve, one frequency and a
              10-frequency sweep (2 modes), their cost relative to the steady solve, memory per
              cell, Krylov iterations against k_red, and the preconditioner reuse policies
  timedomain  (a) nonlinear time marching to a periodic state (3 periods; steps per period
              doubled until the first harmonic is within 0.5 % of its step-converged
              (Richardson) value), (b) the paper's pseudo-time SDEu, (c) sdeu lfd: times, the
              ratios (a)/(c) and (b)/(c), agreement of the loads; a figure per case

Results: <out>/bench.md (tables), <out>/*.json (raw), <out>/timedomain_<case>.png.
"""
import argparse
import json
import math
import os
import platform
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Debian's matplotlib belongs to /usr/bin/python3; another python3 first on the
# PATH (pyenv) may lack it: run under Debian's then.
try:
    import matplotlib  # noqa: F401
except ImportError:
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3"):
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)

CASES = {
    "naca0012_m05": dict(file="cases/naca0012_m05.opts", k_td=[0.5, 2.0], k_sweep=[0.4 * (i + 1) for i in range(10)]),
    # transonic: 0.01 deg is already outside the linear range of the shock motion (tests/cli/timedomain_long.sh)
    "naca64a010_m0796": dict(file="cases/naca64a010_m0796.opts", k_td=[0.1, 0.404], amplitude=0.001,
                             k_sweep=[0.05, 0.1, 0.15, 0.202, 0.25, 0.3, 0.404, 0.45, 0.5, 0.606]),
    "parabolic_m14": dict(file="cases/parabolic_m14.opts", k_td=[0.5, 1.0], k_sweep=[0.2 * (i + 1) for i in range(10)]),
}


def machine():
    model = "unknown"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = ""
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal"):
                mem = "%.0f GiB" % (int(line.split()[1]) / 1024 / 1024)
    except OSError:
        pass
    return "%s, %d cores, %s, %s, %s" % (model, os.cpu_count() or 0, mem, platform.system(), time.strftime("%Y-%m-%d"))


class Runner:
    def __init__(self, build, scratch):
        self.sdeu = os.path.join(build, "sdeu")
        self.build = build
        self.scratch = scratch

    def run(self, command, case, outdir, *extra, check=True):
        """Run `sdeu command case extra` in <scratch>/outdir; returns (json dict or None, seconds, max RSS MiB)."""
        out = os.path.join(self.scratch, outdir)
        args = [self.sdeu, command]
        if case:
            args.append(os.path.join(ROOT, case))
        args += ["-output_dir", out, "-quiet"] + [str(e) for e in extra]
        timer = ["/usr/bin/time", "-f", "%M"] if os.path.exists("/usr/bin/time") else []
        t0 = time.time()
        p = subprocess.run(timer + args, capture_output=True, text=True)
        wall = time.time() - t0
        rss = None
        if timer:
            try:
                rss = int(p.stderr.strip().splitlines()[-1]) / 1024.0
            except (ValueError, IndexError):
                rss = None
        if p.returncode != 0 and check:
            sys.stderr.write(p.stdout + p.stderr)
            raise SystemExit("bench: %s failed" % " ".join(args))
        name = {"steady": "steady.json", "lfd": "lfd.json", "unsteady": "unsteady.json"}.get(command)
        data = None
        if name and os.path.exists(os.path.join(out, name)):
            data = json.load(open(os.path.join(out, name)))
        return data, wall, rss


def table(header, rows):
    widths = [max(len(str(h)), *(len(str(r[i])) for r in rows)) for i, h in enumerate(header)]
    line = "| " + " | ".join(str(h).ljust(w) for h, w in zip(header, widths)) + " |"
    sep = "|" + "|".join("-" * (w + 2) for w in widths) + "|"
    body = ["| " + " | ".join(str(c).ljust(w) for c, w in zip(r, widths)) + " |" for r in rows]
    return "\n".join([line, sep] + body)


def section_core(r, md, raw):
    exe = os.path.join(r.build, "bench", "bench_core_residual")
    p = subprocess.run([exe], capture_output=True, text=True, check=True)
    md.append("## Discretization cost per cell (one core)\n\n```\n" + p.stdout.strip() + "\n```\n")
    raw["core"] = p.stdout


def section_steady(r, md, raw):
    base = ["-grid_airfoil", "naca0012", "-mach", "0.8", "-alpha", "1.25", "-steady_write_vtk", "0"]
    variants = [
        ("GMRES + ILU(1) of the first-order Jacobian, BAIJ (default)", []),
        ("ILU(1) of the exact Jacobian", ["-steady_jacobian", "exact"]),
        ("ILU(2) of the exact Jacobian", ["-steady_jacobian", "exact", "-steady_pc_factor_levels", "2"]),
        ("ILU(0), first-order", ["-steady_pc_factor_levels", "0"]),
        ("ILU(2), first-order", ["-steady_pc_factor_levels", "2"]),
        ("ILU(1), RCM ordering", ["-steady_pc_factor_mat_ordering_type", "rcm"]),
        ("ILU(1), AIJ", ["-steady_mat_type", "aij"]),
        ("LU of the exact Jacobian, UMFPACK (AIJ)", ["-steady_jacobian", "exact", "-steady_pc_type", "lu",
                                                    "-steady_pc_factor_mat_solver_type", "umfpack"]),
        ("LU of the exact Jacobian, MUMPS", ["-steady_jacobian", "exact", "-steady_pc_type", "lu",
                                            "-steady_pc_factor_mat_solver_type", "mumps"]),
        ("LU of the exact Jacobian, PETSc (nested dissection)", ["-steady_jacobian", "exact", "-steady_pc_type", "lu",
                                                                "-steady_mat_type", "aij"]),
    ]
    rows, res = [], []
    stale = os.path.join(r.scratch, "steady_bench", "steady.json")
    for label, extra in variants:
        d, rss = best_of(lambda: r.run("steady", None, "steady_bench", *(base + extra), check=False),
                         lambda d: d["wall_seconds"], stale)
        if d is None:
            rows.append([label, "failed", "", "", "", "", "", "", ""])
            continue
        s = d["seconds"]
        n = max(1, d["nonlinear_iterations"])
        rows.append([label, d["nonlinear_iterations"], d["linear_iterations"], "%.1e" % d["residual_ratio"],
                     "%.2f" % d["wall_seconds"], "%.3f" % (s["jacobian_assembly"] / n), "%.3f" % (s["pc_setup"] / n),
                     "%.3f" % (s["ksp_solve"] / n), "%.0f" % rss if rss else "?"])
        res.append(dict(label=label, options=extra, steady=d, rss_mib=rss))
    raw["steady"] = res
    default = res[0]["steady"]
    md.append("## Steady Newton-Krylov: NACA 0012, Mach 0.8, alpha 1.25 deg, 180 x 30 C-grid (5400 cells)\n")
    md.append("From free stream to the round-off floor of the residual (best of %d runs); seconds per Newton step split into " % REPEATS +
              "Jacobian assembly, preconditioner set-up (factorization) and Krylov solve; memory is the "
              "peak resident size of the whole process.\n")
    md.append(table(["variant", "Newton its", "linear its", "‖R‖/‖R0‖", "seconds", "assembly/step",
                     "factor/step", "Krylov/step", "RSS MiB"], rows))
    md.append("\nDefault: CL %.4f, CD %.5f, CM %.4f. Convergence history of the default run:\n" %
              (default["CL"], default["CD"], default["CM"]))
    hist = [[h["iteration"], "%.3e" % h["residual"], "%.2e" % h["cfl"], h["linear_iterations"],
             "%.3f" % h["relaxation"]] for h in default["history"]]
    md.append(table(["it", "‖R‖", "CFL", "linear its", "relaxation"], hist) + "\n")


REPEATS = 3


def case_option(path, name, default):
    """The value of option `name` in a case file (the last one given), or `default`."""
    value = default
    for line in open(os.path.join(ROOT, path)):
        words = line.split("#", 1)[0].split()
        if len(words) >= 2 and words[0] == name:
            value = words[1]
    return value


def best_of(run, seconds, stale=None):
    """The run (json, peak RSS) with the least seconds(json) out of REPEATS; runs of a second vary
    by +-30 % on this machine. With `stale` (the result file), the file is removed before each run,
    so that a failed run is not read as a result; a failure gives (None, None) and is not repeated."""
    best = (None, None)
    for _ in range(REPEATS):
        if stale and os.path.exists(stale):
            os.remove(stale)
        d, _, rss = run()
        if d is None:
            return None, None
        if best[0] is None or seconds(d) < seconds(best[0]):
            best = (d, rss)
    return best


def section_lfd(r, md, raw):
    md.append("## Frequency domain on the paper grids\n")
    md.append("One frequency = both modes (pitch, plunge) at one k_red; the sweep = 10 frequencies x 2 modes, "
              "the Krylov method and preconditioner of the case file (flexible BiCGStab + sdeu's block ILU(2) of the "
              "compact exact Jacobian in RCM order on the C-grids; FGMRES + its ILU(1) of the exact Jacobian in RCM "
              "order on the H-grid; bfloat16 factors applied in float arithmetic), -lfd_reuse sweep (the default: "
              "on the C-grids it gives reuse up after a probe and renews the preconditioner at each frequency, on the "
              "H-grid it keeps one across the sweep while that pays), "
              "each solve started from the best combination of the earlier solutions, the operator "
              "J + i omega V applied with J in real arithmetic, to the default "
              "relative residual 1e-5 (loads to about 1e-5). Ratios to the steady solve "
              "of the same case, measured in this run; every time is the best of %d runs.\n" % REPEATS)
    rows, its_rows, reuse_rows, ksp_rows, out = [], [], [], [], {}
    pc_rows, fill_rows, stack_rows, pcm_rows, relax_rows = [], [], [], [], []
    for name, c in CASES.items():
        steady, rss_s = best_of(lambda: r.run("steady", c["file"], "lfd_" + name, "-steady_write_vtk", "0"),
                                lambda d: d["wall_seconds"])
        one, _ = best_of(lambda: r.run("lfd", c["file"], "lfd_" + name, "-lfd_k_red", c["k_td"][0], "-lfd_write_vtk", "0"),
                         lambda d: d["wall_seconds"])
        ks = ",".join("%g" % k for k in c["k_sweep"])
        sweep, rss_l = best_of(lambda: r.run("lfd", c["file"], "lfd_" + name, "-lfd_k_red", ks, "-lfd_write_vtk", "0"),
                               lambda d: d["wall_seconds"])
        # one frequency: the whole lfd run (Jacobian, motion sources, preconditioner, both solves, loads)
        t_s, t_1 = steady["wall_seconds"], one["wall_seconds"]
        t_fixed = one["seconds_jacobian_assembly"] + one["seconds_motion_source"]
        t_10 = sweep["wall_seconds"]
        rows.append([name, steady["cells"], steady["nonlinear_iterations"], "%.2f" % t_s, "%.3f" % t_1,
                     "%.3f" % t_fixed, "%.0f %%" % (100 * t_1 / t_s), "%.2f" % t_10, "%.2f" % (t_10 / t_s),
                     "%.0f %%" % (100 * (t_10 - t_1) / 9 / t_s),
                     "%.1f" % (1024.0 * rss_l / steady["cells"]) if rss_l else "?"])
        for e in sweep["results"]:
            if e["mode"] == "pitch":
                its_rows.append([name, "%g" % e["k_red"], e["linear_iterations"], "%.3f" % e["wall_seconds"],
                                 "yes" if e["preconditioner_built"] else ""])
        for pol in ("none", "frequency", "sweep"):
            d, _ = best_of(lambda: r.run("lfd", c["file"], "lfd_" + name, "-lfd_k_red", ks, "-lfd_write_vtk", "0",
                                         "-lfd_reuse", pol), lambda d: d["wall_seconds"])
            its = sum(e["linear_iterations"] for e in d["results"])
            built = sum(1 for e in d["results"] if e["preconditioner_built"])
            reuse_rows.append([name, pol, built, its, "%.2f" % d["wall_seconds"]])
        # the Krylov method: the case files' choice against the other one, same sweep
        for ksp in ("fgmres", "fbcgs"):
            d, _ = best_of(lambda: r.run("lfd", c["file"], "lfd_" + name, "-lfd_k_red", ks, "-lfd_write_vtk", "0",
                                         "-lfd_ksp_type", ksp), lambda d: d["wall_seconds"])
            ksp_rows.append([name, ksp, sum(e["linear_iterations"] for e in d["results"]), "%.2f" % d["wall_seconds"]])
        # the preconditioner's implementation: sdeu's block ILU (single, bfloat16, double factors) against
        # PETSc's ILU of the assembled complex matrix, same fill level and ordering
        base = ["-lfd_write_vtk", "0"]
        storage = case_option(c["file"], "-lfd_ilu_precision", "single")
        for label, opts in (("sdeu block ILU, single-precision factors, float arithmetic", ["-lfd_ilu_precision", "single"]),
                            ("sdeu block ILU, bfloat16 factors, float arithmetic", ["-lfd_ilu_precision", "half"]),
                            ("sdeu block ILU, double-precision factors and arithmetic", ["-lfd_ilu_precision", "double"]),
                            ("PETSc ILU (-lfd_pc_type ilu)", ["-lfd_pc_type", "ilu"])):
            d1, _ = best_of(lambda: r.run("lfd", c["file"], "lfd_" + name, "-lfd_k_red", c["k_td"][0], *base, *opts),
                            lambda d: d["wall_seconds"])
            dn, _ = best_of(lambda: r.run("lfd", c["file"], "lfd_" + name, "-lfd_k_red", ks, *base, *opts),
                            lambda d: d["wall_seconds"])
            if opts and opts[-1] == storage:
                label += " (case file)"
            pc_rows.append([name, label, "%.3f" % d1["wall_seconds"], "%.2f" % dn["wall_seconds"],
                            sum(e["linear_iterations"] for e in dn["results"])])
        # the preconditioning matrix: the exact Jacobian, the first-order one, the compact compression
        pcm_case = case_option(c["file"], "-lfd_jacobian", "exact")
        for pcm in ("exact", "first_order", "compact"):
            sub = "lfd_%s_%s" % (name, pcm)
            res = []
            for k in (c["k_td"][0], ks):
                d, _ = best_of(lambda: r.run("lfd", c["file"], sub, "-lfd_k_red", k, *base, "-lfd_jacobian", pcm,
                                             check=False), lambda d: d["wall_seconds"],
                               stale=os.path.join(r.scratch, sub, "lfd.json"))
                res.append(d)
            label = pcm + (" (case file)" if pcm == pcm_case else "")
            if res[0] is None or res[1] is None:
                pcm_rows.append([name, label, "does not converge", "", ""])
            else:
                pcm_rows.append([name, label, "%.3f" % res[0]["wall_seconds"], "%.2f" % res[1]["wall_seconds"],
                                 sum(e["linear_iterations"] for e in res[1]["results"])])
        # the fill level around the case file's, and the modes stacked or one by one
        level = int(case_option(c["file"], "-lfd_pc_factor_levels", "2"))
        for lev in sorted({max(0, level - 1), level, level + 1}):
            d, _ = best_of(lambda: r.run("lfd", c["file"], "lfd_" + name, "-lfd_k_red", ks, *base,
                                         "-lfd_pc_factor_levels", lev), lambda d: d["wall_seconds"])
            fill_rows.append([name, "ILU(%d)%s" % (lev, " (case file)" if lev == level else ""),
                              sum(e["linear_iterations"] for e in d["results"]), "%.2f" % d["wall_seconds"]])
        # the relaxed modified ILU: omega of the dropped fill onto the diagonal
        relax = float(case_option(c["file"], "-lfd_ilu_relax", "0"))
        for w in sorted({0.0, 0.25, 0.5, relax}):
            d1, _ = best_of(lambda: r.run("lfd", c["file"], "lfd_" + name, "-lfd_k_red", c["k_td"][0], *base,
                                          "-lfd_ilu_relax", w), lambda d: d["wall_seconds"])
            dn, _ = best_of(lambda: r.run("lfd", c["file"], "lfd_" + name, "-lfd_k_red", ks, *base,
                                          "-lfd_ilu_relax", w), lambda d: d["wall_seconds"])
            relax_rows.append([name, "%g%s" % (w, " (case file)" if w == relax else ""), "%.3f" % d1["wall_seconds"],
                               "%.2f" % dn["wall_seconds"], sum(e["linear_iterations"] for e in dn["results"])])
        stacked = case_option(c["file"], "-lfd_stack_modes", "false")
        for st in ("false", "true"):
            d1, _ = best_of(lambda: r.run("lfd", c["file"], "lfd_" + name, "-lfd_k_red", c["k_td"][0], *base,
                                          "-lfd_stack_modes", st), lambda d: d["wall_seconds"])
            d, _ = best_of(lambda: r.run("lfd", c["file"], "lfd_" + name, "-lfd_k_red", ks, *base,
                                         "-lfd_stack_modes", st), lambda d: d["wall_seconds"])
            stack_rows.append([name, ("stacked" if st == "true" else "one by one") + (" (case file)" if st == stacked else ""),
                               "%.3f" % d1["wall_seconds"],
                               sum(e["linear_iterations"] for e in d["results"]) // (2 if st == "true" else 1),
                               "%.2f" % d["wall_seconds"]])
        out[name] = dict(steady=steady, one=one, sweep=sweep)
    md.append(table(["case", "cells", "Newton its", "steady s", "1 frequency s", "of which Jacobian + sources s",
                     "1 freq / steady", "10-freq sweep s", "sweep / steady", "each further freq / steady",
                     "KiB per cell (lfd peak RSS)"], rows))
    md.append("\n'1 frequency' is the whole `sdeu lfd` run at one k_red (wall_seconds of lfd.json: Jacobian, motion "
              "sources, preconditioner, both solves, loads); 'each further freq' is (sweep - 1 frequency) / 9, the "
              "marginal cost of a frequency once the Jacobian and motion sources exist.\n")
    md.append("\n### Krylov iterations against k_red (pitch; the case file's solver and reuse policy: flexible BiCGStab on the C-grids, FGMRES on the H-grid, -lfd_reuse sweep on all)\n")
    md.append(table(["case", "k_red", "Krylov its", "seconds", "new preconditioner"], its_rows))
    def subsection(title, header, rows, text=None):
        md.append("\n### %s; best of %d runs)\n" % (title, REPEATS))
        if text:
            md.append(text + "\n")
        md.append(table(header, rows) + "\n")

    subsection("Preconditioner reuse policies (10 frequencies x 2 modes",
               ["case", "policy", "factorizations", "Krylov its (total)", "seconds"], reuse_rows)
    subsection("Krylov method (10 frequencies x 2 modes, the case file's reuse policy", ["case", "-lfd_ksp_type", "Krylov its (total)",
                                                                       "seconds"], ksp_rows,
               "BiCGStab counts an iteration per two operator and two preconditioner applications, GMRES per one; "
               "both flexible (fbcgs, fgmres), as the block ILU in float arithmetic needs.")
    one_and_sweep = ["1 frequency s", "sweep s", "Krylov its (sweep)"]
    subsection("Preconditioner implementation (same fill level and ordering", ["case", "preconditioner"] + one_and_sweep,
               pc_rows, "One frequency (2 modes) and the 10 x 2 sweep. sdeu's block ILU keeps its factors planar (re, im) "
               "and applies them with vector kernels; in double precision it is the same preconditioner as PETSc's "
               "(tests: Lfd.BlockIluIsPetscIlu).")
    subsection("Preconditioning matrix (-lfd_jacobian; same ILU", ["case", "-lfd_jacobian"] + one_and_sweep, pcm_rows,
               "exact: the Jacobian itself; first_order: the first-order scheme's Jacobian (a second Jacobian "
               "pass); compact: the exact Jacobian with each coupling to a next-but-one cell added to the face "
               "neighbour in between (block row sums kept, no second pass).")
    subsection("ILU fill level (10 frequencies x 2 modes", ["case", "preconditioner", "Krylov its (total)", "seconds"],
               fill_rows)
    subsection("ILU relaxation (-lfd_ilu_relax; one frequency and the 10 x 2 sweep", ["case", "omega"] + one_and_sweep,
               relax_rows, "Relaxed modified ILU: omega times the fill that ILU(k) drops from a row is added to its "
               "diagonal block (0: ILU(k); 1: modified ILU, which keeps the block-row sums). Krylov iterations summed "
               "over the solves of both modes (a stacked solve counts for each).")
    subsection("Modes stacked or one by one (-lfd_stack_modes; one frequency and the 10 x 2 sweep",
               ["case", "modes", "1 frequency s", "Krylov its (sweep)", "sweep s"], stack_rows,
               "Stacked: both modes of a frequency in one Krylov iteration (the factors streamed once per application "
               "for both; iterations counted once). One by one: each mode starts from the best combination of the "
               "solutions so far, the other mode's at the same frequency included.")
    raw["lfd"] = out


def richardson(values):
    """Step-converged first harmonic from the two finest BDF2 runs (order 2)."""
    a, b = values[-2], values[-1]
    return b + (b - a) / 3.0


def section_timedomain(r, md, raw, amplitude=0.01):
    md.append("## Time marching (a), pseudo-time SDEu (b) and the direct frequency-domain solve (c)\n")
    md.append("Pitch, amplitude %g deg for (a) (0.001 deg for the transonic case, whose shock response is "
              "measurably nonlinear at 0.01 deg). (a): BDF2 dual time stepping, at least 3 periods and "
              "then on until the first harmonics of c_L and c_M change by at most 5e-4 over a period "
              "(-unsteady_periodic_tol), Newton inner "
              "iterations to 1e-8; steps per period doubled from 16 until the first harmonic of c_L is "
              "within 0.5 %% of the Richardson-extrapolated step-converged value (the time of that run is "
              "the cost of (a)). (b): Richardson iteration with one SSOR sweep of the first-order "
              "Jacobian plus V/dtau at the largest stable pseudo CFL of the case file (40, 30, 1000), the paper's "
              "implicit pseudo-time marching, to the same relative residual 1e-5 as (c). (c): sdeu lfd with the "
              "case file's Krylov method + ILU, one mode; the times of (b) and (c) include the Jacobian assembly and "
              "the motion source and are the best of %d runs; (a) is one run.\n" % (amplitude, REPEATS))
    rows, out = [], {}
    for name, c in CASES.items():
        r.run("steady", c["file"], "td_" + name, "-steady_write_vtk", "0")
        case_out = []
        for k in c["k_td"]:
            def t_lfd(d):  # the solve, its Jacobian assembly and its motion source
                return d["results"][0]["wall_seconds"] + d["seconds_jacobian_assembly"] + d["seconds_motion_source"]
            lfd, _ = best_of(lambda: r.run("lfd", c["file"], "td_" + name, "-lfd_k_red", k, "-lfd_modes", "pitch",
                                           "-lfd_write_vtk", "0"), t_lfd)
            t_c = t_lfd(lfd)
            cl_c = complex(*lfd["results"][0]["CL"])
            t0 = time.time()
            stale = os.path.join(r.scratch, "td_pt_" + name, "lfd.json")
            pt, _ = best_of(lambda: r.run("lfd", c["file"], "td_pt_" + name, "-lfd_k_red", k, "-lfd_modes", "pitch",
                                          "-lfd_write_vtk", "0", "-lfd_pseudo_time", "-lfd_ksp_max_it", 30000,
                                          check=False), t_lfd, stale)
            if pt is None:  # pseudo time did not reach the tolerance within 30000 steps
                t_b, cl_b = float("nan"), complex(float("nan"), float("nan"))
                b_note = "no convergence in 30000 steps (%.0f s)" % (time.time() - t0)
            else:
                t_b = t_lfd(pt)
                cl_b = complex(*pt["results"][0]["CL"])
                b_note = ""
            amp = c.get("amplitude", amplitude)
            runs, steps = [], 16
            while True:
                # at least 3 periods, then on until the first harmonics change by at most 5e-4 over one
                td, _, _ = r.run("unsteady", c["file"], "td_" + name, "-unsteady_k_red", k, "-unsteady_amplitude",
                                 amp, "-unsteady_periods", 3, "-unsteady_periodic_tol", 5e-4,
                                 "-unsteady_max_periods", 12, "-unsteady_steps_per_period", steps)
                runs.append((steps, td))
                if len(runs) >= 3:
                    cls = [complex(*x[1]["CL"]) for x in runs]
                    conv = richardson(cls)
                    errs = [abs(v - conv) / abs(conv) for v in cls]
                    good = [i for i, e in enumerate(errs[:-1]) if e <= 5e-3]
                    if good or steps >= 512:
                        break
                steps *= 2
            cls = [complex(*x[1]["CL"]) for x in runs]
            conv = richardson(cls)
            errs = [abs(v - conv) / abs(conv) for v in cls]
            pick = next((i for i, e in enumerate(errs) if e <= 5e-3), len(runs) - 1)
            periods = runs[pick][1]["periods"]
            t_a = runs[pick][1]["wall_seconds"]
            cl_a = cls[pick]
            rows.append([name, "%g" % k, "%g" % amp, periods, runs[pick][0], "%.2f" % t_a, b_note or "%.2f" % t_b, "%.3f" % t_c,
                         "%.0f" % (t_a / t_c), "-" if b_note else "%.0f" % (t_b / t_c),
                         "%.2f %%" % (100 * abs(conv - cl_c) / abs(cl_c)),
                         "-" if b_note else "%.3f %%" % (100 * abs(cl_b - cl_c) / abs(cl_c)),
                         "%.1e" % runs[pick][1]["periodicity_error"]])
            case_out.append(dict(k=k, lfd=lfd, pseudo=pt, pseudo_note=b_note, cl_b=[cl_b.real, cl_b.imag], td=[dict(steps=s, json=d) for s, d in runs],
                                 td_converged=[conv.real, conv.imag], errors=errs, t_a=t_a, t_b=t_b, t_c=t_c,
                                 steps=runs[pick][0], periods=periods, amplitude=amp))
        # sweep: (c) measured for 10 frequencies, (a) and (b) as the sum over the 10 frequencies of the
        # per-frequency times measured above, interpolated in k (labelled as such)
        ks = ",".join("%g" % k for k in c["k_sweep"])
        sweep, _ = best_of(lambda: r.run("lfd", c["file"], "td_" + name, "-lfd_k_red", ks, "-lfd_modes", "pitch",
                                         "-lfd_write_vtk", "0"), lambda d: d["wall_seconds"])
        out[name] = dict(points=case_out, sweep_lfd_seconds=sweep["wall_seconds"], sweep=sweep)
        plot_timedomain(r.out, name, case_out, sweep)
    md.append(table(["case", "k_red", "amplitude deg", "periods", "steps/period", "(a) s", "(b) s", "(c) s", "(a)/(c)", "(b)/(c)",
                     "a vs c (c_L,1)", "b vs c", "periodicity"], rows))
    srows = []
    for name, o in out.items():
        ta = sum(p["t_a"] for p in o["points"])
        tb = sum(p["t_b"] for p in o["points"])  # nan if pseudo time failed somewhere
        n = len(o["points"])
        srows.append([name, "%.2f" % o["sweep_lfd_seconds"], "%.0f (= 10 x mean of the %d measured)" % (10 * ta / n, n),
                      "%.0f (= 10 x mean of the %d measured)" % (10 * tb / n, n),
                      "%.0f" % (10 * ta / n / o["sweep_lfd_seconds"]), "%.0f" % (10 * tb / n / o["sweep_lfd_seconds"])])
    md.append("\n### 10-frequency sweep (pitch)\n")
    md.append("(c) is measured for the whole sweep (best of 3 runs); (a) and (b) cost the same per "
              "frequency whatever the frequency is to first order, so their sweep is 10 x the mean of the "
              "frequencies measured above (an extrapolation, said so).\n")
    md.append(table(["case", "(c) sweep s", "(a) sweep s", "(b) sweep s", "(a)/(c)", "(b)/(c)"], srows) + "\n")
    raw["timedomain"] = out


def plot_timedomain(out_dir, name, points, sweep):
    """Re and Im of c_L,1 against k_red: (c) over the sweep, (a) and (b) at the measured points."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("bench: no matplotlib, figure of %s skipped" % name)
        return
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    kk = [e["k_red"] for e in sweep["results"]]
    for i, part in enumerate((lambda z: z.real, lambda z: z.imag)):
        ax[i].plot(kk, [part(complex(*e["CL"])) for e in sweep["results"]], "o-", label="(c) SDEu, direct (sdeu lfd)")
        ax[i].plot([p["k"] for p in points], [part(complex(*p["cl_b"])) for p in points], "x", ms=10,
                   label="(b) SDEu, pseudo-time")
        ax[i].plot([p["k"] for p in points], [part(complex(*p["td_converged"])) for p in points], "s", mfc="none",
                   ms=10, label="(a) nonlinear time marching")
        ax[i].set_xlabel("k_red = omega c / U")
        ax[i].set_ylabel(("Re" if i == 0 else "Im") + " c_L,1 per rad")
        ax[i].grid(alpha=0.3)
    ax[0].legend(fontsize=8)
    fig.suptitle(name + ": first harmonic of the lift, pitch")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "timedomain_%s.png" % name), dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results"))
    ap.add_argument("--sections", default="core,steady,lfd,timedomain")
    ap.add_argument("--plot-only", action="store_true", help="redraw the figures from <out>/bench.json")
    a = ap.parse_args()
    if a.plot_only:
        raw = json.load(open(os.path.join(a.out, "bench.json")))
        for name, o in raw.get("timedomain", {}).items():
            plot_timedomain(a.out, name, o["points"], o["sweep"])
        return
    os.makedirs(a.out, exist_ok=True)
    scratch = os.path.join(a.out, "scratch")
    r = Runner(a.build, scratch)
    r.out = a.out
    md = ["# sdeu benchmark\n", "Machine: %s. Command: `python3 bench/run_bench.py`.\n" % machine()]
    raw = {"machine": machine()}
    tag = "bench" if a.sections == "core,steady,lfd,timedomain" else "bench_" + a.sections.replace(",", "_")

    def save():  # after every section, so a failure later keeps what was measured
        with open(os.path.join(a.out, tag + ".md.tmp"), "w") as f:
            f.write("\n".join(md) + "\n")
        os.replace(os.path.join(a.out, tag + ".md.tmp"), os.path.join(a.out, tag + ".md"))
        with open(os.path.join(a.out, tag + ".json.tmp"), "w") as f:
            json.dump(raw, f, indent=1, default=str)
        os.replace(os.path.join(a.out, tag + ".json.tmp"), os.path.join(a.out, tag + ".json"))

    for s in a.sections.split(","):
        t0 = time.time()
        {"core": section_core, "steady": section_steady, "lfd": section_lfd, "timedomain": section_timedomain}[s](r, md, raw)
        print("bench: section %s done in %.0f s" % (s, time.time() - t0), flush=True)
        save()
    text = "\n".join(md) + "\n"
    shutil.rmtree(scratch, ignore_errors=True)
    print(text)


if __name__ == "__main__":
    main()
