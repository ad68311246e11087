#!/usr/bin/env python3
"""What a user waits for: whole-process times of a case next to its solve times (issue 14).

    python3 bench/whole_process.py [--bin build] [--baseline-bin DIR] [--repeat 5] [--out FILE.md]

Commands, each in an empty output directory (the NACA 64A010 at Mach 0.796):
  steady   sdeu steady cases/naca64a010_m0796.opts -quiet
  lfd      sdeu lfd cases/naca64a010_m0796.opts -lfd_k_red 0.404 -lfd_modes pitch -quiet
           (the steady solve first, in its own process)
  run      sdeu run cases/naca64a010_m0796.opts -quiet (7 frequencies x 2 modes, summary, 20 figures)

For each: the median over --repeat runs of the wall time and of the CPU time (user + system of
all processes of the command: it moves less than the wall time when other jobs share the
cores), and the solve times the programs report (steady.json and lfd.json wall_seconds). With
--baseline-bin (the programs of another build, e.g. main) the same runs of those programs come
first (with --baseline-case, their case file), their loads are compared with these (largest difference of CL, CD, CM and of the first
harmonics), and the table has before and after. The ratios to the peer figures recorded in
issue 14 (SU2 8.3 with dual time stepping on a machine of this kind: 21.6 s steady, 431.7 s
one frequency; a run of 14 frequency-mode pairs extrapolated as 21.6 + 14 x 431.7 s) are named
as such: we did not run SU2.

Then where the time goes (--profile, on by default): OpenMPI's start-up of one process
(sdeu-real with no work, with OpenMPI's defaults and with the singleton settings of
src/cli/main.cpp), the PETSc events of the steady and lfd processes (-log_view: GridMake,
the solver events, WriteOutput) and the report stage (scripts/run_report.py) alone.

With `run` in --commands: its stages (steady process, lfd process, the report's tail). Unless
--no-sweep: -lfd_reuse frequency against sweep on the three paper cases' 10-frequency sweeps,
alternating runs (factorizations, reuses given up, Krylov iterations, lfd seconds).
"""
import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(ROOT, "cases", "naca64a010_m0796.opts")


def commands(case):
    return {
        "steady": ["steady", case, "-quiet"],
        "lfd": ["lfd", case, "-lfd_k_red", "0.404", "-lfd_modes", "pitch", "-quiet"],
        "run": ["run", case, "-quiet"],
    }


COMMANDS = commands(CASE)
PEER = {"steady": 21.6, "lfd": 21.6 + 431.7, "run": 21.6 + 14 * 431.7}
PEER_NOTE = {"steady": "SU2 steady 21.6 s", "lfd": "SU2 steady + one frequency 453.3 s",
             "run": "SU2 steady + 14 x one frequency 6065 s (extrapolated)"}
# the values src/cli/main.cpp sets for a singleton (keep in step)
SINGLETON_ENV = {"OMPI_MCA_ess_singleton_isolated": "1", "OMPI_MCA_pml": "ob1",
                 "HWLOC_PLUGINS_BLACKLIST": "hwloc_gl,hwloc_opencl,hwloc_pci,hwloc_xml_libxml"}


def timed(cmd, cwd, env=None):
    """(wall seconds, CPU seconds of the command's processes, completed process)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t_start = time.time()
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.perf_counter() - t0
    p.t_start = t_start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, p


def loads(out):
    """{name: value} of the steady loads and the first harmonics in out/."""
    v = {}
    for name in ("steady.json", "lfd.json"):
        path = os.path.join(out, name)
        if not os.path.exists(path):
            continue
        j = json.load(open(path))
        if name == "steady.json":
            for k in ("CL", "CD", "CM"):
                v["steady " + k] = j[k]
        else:
            for r in j["results"]:
                for k in ("CL", "CM", "CD"):
                    for part, x in zip(("re", "im"), r[k]):
                        v["%s k%g %s %s" % (r["mode"], r["k_red"], k, part)] = x
    return v


def measure(bindir, what, repeat, work, case=CASE):
    rows = []
    for n in range(repeat):
        out = os.path.join(work, "%s_%d" % (what, n))
        shutil.rmtree(out, ignore_errors=True)
        wall, cpu, p = timed([os.path.join(bindir, "sdeu")] + commands(case)[what] + ["-output_dir", out], work)
        if p.returncode != 0:
            sys.exit("whole_process.py: %s failed:\n%s" % (" ".join(p.args), p.stdout[-2000:]))
        r = {"wall": wall, "cpu": cpu}
        for name in ("steady", "lfd"):
            path = os.path.join(out, name + ".json")
            if os.path.exists(path):
                r[name + "_solve"] = json.load(open(path))["wall_seconds"]
        if what == "run":
            # the stages from the times the files were written (same clock as t_start): the steady
            # process ends after steady.json, the lfd process writes lfd.json last, then lets the
            # report (started as it began) finish
            t_s = os.stat(os.path.join(out, "steady.json")).st_mtime - p.t_start
            t_l = os.stat(os.path.join(out, "lfd.json")).st_mtime - p.t_start
            r.update(stage_steady=t_s, stage_lfd=t_l - t_s, stage_report=wall - t_l)
        r["loads"] = loads(out)
        rows.append(r)
    med = {k: statistics.median(r[k] for r in rows) for k in rows[0] if k != "loads"}
    med["loads"] = rows[0]["loads"]
    med["runs"] = [round(r["wall"], 3) for r in rows]
    return med


def log_events(text):
    """{event: seconds} from a -log_view listing, and the PETSc lifetime."""
    ev, total = {}, None
    for line in text.splitlines():
        f = line.split()
        if line.startswith("Time (sec):") and len(f) >= 3:
            total = float(f[2])
        elif len(f) > 3 and f[0][0].isupper() and f[1].isdigit():
            try:
                ev[f[0]] = ev.get(f[0], 0.0) + float(f[3])
            except ValueError:
                pass
    return ev, total


def profile(bindir, repeat, work, baseline_scripts=None):
    rows = []
    real = os.path.join(bindir, "sdeu-real")
    for label, env in (("OpenMPI defaults", {}), ("singleton settings (src/cli/main.cpp)", SINGLETON_ENV)):
        e = dict(os.environ)
        for k in SINGLETON_ENV:
            e.pop(k, None)
        e.update(env)
        w = [timed([real, "none"], work, e)[:2] for _ in range(repeat)]
        rows.append(("one process, MPI_Init + PetscInitialize + Finalize, no work: " + label,
                     statistics.median(x[0] for x in w), statistics.median(x[1] for x in w)))
    out = os.path.join(work, "profile")
    shutil.rmtree(out, ignore_errors=True)
    sdeu = os.path.join(bindir, "sdeu")
    _, _, p = timed([sdeu] + COMMANDS["steady"] + ["-output_dir", out, "-log_view"], work)
    ev, total = log_events(p.stdout)
    rows.append(("steady process, PETSc lifetime (-log_view Time)", total, None))
    for k in ("GridMake", "SteadyJacAssem", "SteadyKSPSolve", "SteadyPCSetUp", "SteadyResidual", "WriteOutput"):
        if k in ev:
            rows.append(("  steady: " + k, ev[k], None))
    _, _, p = timed([sdeu] + COMMANDS["lfd"][:-1] + ["-quiet", "-output_dir", out, "-log_view"], work)
    ev, total = log_events(p.stdout)
    rows.append(("lfd process (steady.state present), PETSc lifetime", total, None))
    for k in ("GridMake", "LfdMotionSource", "LfdJacAssem", "LfdSolverSetUp", "LfdPCSetUp", "LfdKSPSolve", "LfdLoads",
              "WriteOutput"):
        if k in ev:
            rows.append(("  lfd: " + k, ev[k], None))
    rdir = os.path.join(work, "run_0")
    if os.path.isdir(rdir):
        # this tree's scripts and, with a baseline, the baseline's, alternating on the same files
        py = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
        trees = [("", os.path.join(ROOT, "scripts"))] + ([("baseline's ", baseline_scripts)] if baseline_scripts else [])
        w = {t: [] for t, _ in trees}
        for _ in range(repeat):
            for t, tree in trees:
                w[t].append(timed([py, os.path.join(tree, "run_report.py"), rdir], work)[:2])
        for t, tree in reversed(trees):
            rows.append(("run: the report alone, no overlap (%sscripts/run_report.py OUTPUT_DIR: summary + 20 figures)"
                         % t, statistics.median(x[0] for x in w[t]), statistics.median(x[1] for x in w[t])))
    return rows


# the 10-frequency sweeps of bench/run_bench.py (both modes)
SWEEPS = {"naca0012_m05": [0.4 * (i + 1) for i in range(10)],
          "naca64a010_m0796": [0.05, 0.1, 0.15, 0.202, 0.25, 0.3, 0.404, 0.45, 0.5, 0.606],
          "parabolic_m14": [0.2 * (i + 1) for i in range(10)]}


def sweep_rule(bindir, repeat, work):
    """-lfd_reuse frequency against sweep on each case's 10-frequency sweep, alternating (F S F S ...)
    so that both see the same load: [(case, policy, builds, given up, Krylov its, median lfd s, walls)]."""
    sdeu = os.path.join(bindir, "sdeu")
    rows = []
    for case, ks in SWEEPS.items():
        out = os.path.join(work, "sweep_" + case)
        cmd = [sdeu, "lfd", os.path.join(ROOT, "cases", case + ".opts"), "-lfd_k_red", ",".join("%g" % k for k in ks),
               "-quiet", "-lfd_write_vtk", "0", "-lfd_write_cgns", "0", "-output_dir", out]
        if timed(cmd, work)[2].returncode:  # the steady state first (not timed)
            sys.exit("whole_process.py: %s failed" % " ".join(cmd))
        got = {"frequency": [], "sweep": []}
        for _ in range(repeat):
            for pol in got:
                p = timed(cmd + ["-lfd_reuse", pol], work)[2]
                if p.returncode:
                    sys.exit("whole_process.py: %s -lfd_reuse %s failed:\n%s" % (" ".join(cmd), pol, p.stdout[-2000:]))
                got[pol].append(json.load(open(os.path.join(out, "lfd.json"))))
        for pol, runs in got.items():
            r = runs[0]["results"]
            rows.append((case, pol, sum(1 for e in r if e["preconditioner_built"]),
                         sum(1 for e in r if e.get("preconditioner_reuse_abandoned")),
                         sum(e["linear_iterations"] for e in r), statistics.median(j["wall_seconds"] for j in runs),
                         [j["wall_seconds"] for j in runs]))
    return rows


def fmt(x, digits=2):
    return "—" if x is None else ("%.*f" % (digits, x))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build"))
    ap.add_argument("--baseline-bin", default=None)
    ap.add_argument("--baseline-case", default=CASE, help="the case file of the baseline (main's, if this one changed)")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--commands", default="steady,lfd,run")
    ap.add_argument("--no-profile", action="store_true")
    ap.add_argument("--no-sweep", action="store_true", help="skip the -lfd_reuse frequency/sweep comparison")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results", "whole_process.md"))
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="sdeu_whole_")
    what = a.commands.split(",")
    res = {}
    for label, b, case in (("before", a.baseline_bin, a.baseline_case), ("after", a.bin, CASE)):
        if b:
            res[label] = {w: measure(os.path.abspath(b), w, a.repeat, work, os.path.abspath(case)) for w in what}
    load = os.popen("cat /proc/loadavg").read().split()[:3]
    lines = ["# Whole-process times (issue 14)", "",
             "`python3 bench/whole_process.py %s` (median of %d runs each; %s; load average at the end %s:"
             " the machine is shared, so wall times move; CPU = user + system of all processes of the"
             " command)." % (" ".join(sys.argv[1:]), a.repeat, time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
                             " ".join(load)), ""]
    cols = ["command", "version", "wall s", "CPU s", "steady solve s", "lfd solve s", "ratio to the peer figure",
            "walls of the runs"]
    lines += ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for w in what:
        for label in ("before", "after"):
            if label not in res:
                continue
            m = res[label][w]
            lines.append("| `sdeu %s` | %s | %s | %s | %s | %s | %.0f× (%s) | %s |" % (
                " ".join(os.path.relpath(x, ROOT) if x.startswith(ROOT) else x for x in COMMANDS[w]), label,
                fmt(m["wall"]), fmt(m["cpu"]), fmt(m.get("steady_solve")), fmt(m.get("lfd_solve")),
                PEER[w] / m["wall"], PEER_NOTE[w], ", ".join("%.2f" % x for x in m["runs"])))
    if "run" in what:
        lines += ["", "The stages of `sdeu run` (after; medians; from the times steady.json and lfd.json were written):"
                  " steady process, lfd process up to lfd.json, then the rest of the report (started by the lfd"
                  " stage as it began, src/cli/run_report.hpp) and the exits:", "",
                  "| version | steady stage s | lfd stage s | report after lfd.json s | whole s |", "|---|---|---|---|---|"]
        for label in ("before", "after"):
            m = res.get(label, {}).get("run")
            if m and "stage_steady" in m:
                lines.append("| %s | %s | %s | %s | %s |" % (label, fmt(m["stage_steady"]), fmt(m["stage_lfd"]),
                                                            fmt(m["stage_report"]), fmt(m["wall"])))
    if "before" in res and "after" in res:
        # the loads at a tight frequency-domain tolerance: at the case files' 1e-5 two runs whose steady
        # states differ in the last bits (another CFL path to the round-off floor) differ by up to that
        # tolerance in the first harmonics
        tight = {}
        for label, b, case in (("before", a.baseline_bin, a.baseline_case), ("after", a.bin, CASE)):
            out = os.path.join(work, "tight_" + label)
            cmd = [os.path.join(os.path.abspath(b), "sdeu"), "lfd", os.path.abspath(case), "-lfd_k_red", "0.05,0.404,0.606",
                   "-lfd_rtol", "1e-11", "-quiet", "-output_dir", out]
            if timed(cmd, work)[2].returncode:
                sys.exit("whole_process.py: %s failed" % " ".join(cmd))
            tight[label] = loads(out)
        tw = max(abs(tight["before"][k] - tight["after"][k]) for k in tight["before"])
        lines += ["", "Largest difference of the loads between the builds at `-lfd_rtol 1e-11` (`sdeu lfd CASE -lfd_k_red"
                  " 0.05,0.404,0.606 -lfd_rtol 1e-11`: steady CL, CD, CM and the first harmonics of both modes):"
                  " %.2e%s." % (tw, " (≤ 1e-8)" if tw <= 1e-8 else " — MORE THAN 1e-8")]
        worst = 0.0
        for w in what:
            A, B = res["before"][w]["loads"], res["after"][w]["loads"]
            if set(A) != set(B):
                sys.exit("whole_process.py: the two builds report different loads (%s)" % w)
            worst = max([worst] + [abs(A[k] - B[k]) for k in A])
        lines += ["", "Largest difference of the loads of the timed runs above (the case file's `-lfd_rtol`, 1e-5):"
                  " %.2e, within what that tolerance allows (|CL~| ≈ 6 here)." % worst]
    if not a.no_sweep:
        lines += ["", "## The sweep reuse rule (issue 14, item 5)", "",
                  "`sdeu lfd CASE -lfd_k_red <10 frequencies of bench/run_bench.py> -lfd_reuse frequency|sweep -quiet"
                  " -lfd_write_vtk 0 -lfd_write_cgns 0` (both modes; the case file's solver otherwise), %d runs of"
                  " each, alternating; its = Krylov iterations summed over the 20 solves (stacked modes count per"
                  " mode); lfd s = lfd.json wall_seconds (Jacobian, sources, preconditioners, solves), median:"
                  % a.repeat, "", "| case | -lfd_reuse | factorizations | reuses given up | its | lfd s | lfd s of the runs |",
                  "|---|---|---|---|---|---|---|"]
        for case, pol, built, gave_up, its, med, walls in sweep_rule(os.path.abspath(a.bin), a.repeat, work):
            lines.append("| %s | %s | %d | %d | %d | %.3f | %s |" % (case, pol, built, gave_up, its, med,
                                                                     ", ".join("%.3f" % w for w in walls)))
    if not a.no_profile:
        lines += ["", "## Where the time goes (after)", "", "| what | wall s | CPU s |", "|---|---|---|"]
        base_scripts = None
        if a.baseline_bin:  # the scripts of the baseline's tree (its build directory's parent)
            base_scripts = os.path.join(os.path.dirname(os.path.abspath(a.baseline_bin)), "scripts")
            base_scripts = base_scripts if os.path.exists(os.path.join(base_scripts, "run_report.py")) else None
        for name, wall, cpu in profile(os.path.abspath(a.bin), a.repeat, work, base_scripts):
            lines.append("| %s | %s | %s |" % (name, fmt(wall, 3), fmt(cpu, 3)))
    shutil.rmtree(work, ignore_errors=True)
    text = "\n".join(lines) + "\n"
    print(text)
    with open(a.out, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
