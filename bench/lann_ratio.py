#!/usr/bin/env python3
"""The time-domain / lfd ratio of the LANN wing on the paper grid (issue 15, item 10), both legs in one run.

usage: python3 bench/lann_ratio.py [--build build] [--out bench/results] [--scratch /tmp/sdeu_lann_ratio]
                                  [--steps 48] [--periods 3] [--amplitude 0.1] [--no-sweep]

From one steady state (`sdeu steady cases/lann_m082.opts`, run first when SCRATCH holds none)
and one grid (`sdeu grid`, untimed, first: it refreshes SCRATCH/grid.cache, which names the
build that wrote it, so that every timed leg reads the same cached grid and none generates it),
as whole processes one after the other, each under /usr/bin/time:
  lfd       the one frequency below, cold (printed, not counted: see below)
  lfd       sdeu lfd cases/lann_m082.opts -lfd_k_red 0.204 -lfd_modes pitch     (one frequency)
  unsteady  sdeu unsteady cases/lann_m082.opts -unsteady_amplitude 0.1 (--steps x --periods: the
            48 x 3 that put the 0.1 deg harmonics within 0.5 % of lfd, bench/results/lann_bench.md)
  lfd       the same one frequency again
  sweep     sdeu lfd cases/lann_m082.opts -lfd_modes pitch: the case file's 7 frequencies in one
            process (not with --no-sweep); its time over 7 is one frequency's share in a sweep,
            where the Jacobian, the motion sources and the process are shared
The lfd leg runs before and after the time domain so that both see the load of the machine
during the run (it is shared: the load average is printed at each start); its time is the mean
of the two. Before them runs one more lfd, the same command, whose time is printed but not
counted ("cold"): on this VM the first process after the machine was idle runs 2-3 s longer in
user and system time alike (identical code, a minute later: not; most likely the VM's balloon
device, which offers VIRTIO_BALLOON_F_REPORTING: memory left free for a while goes back to the
host, and its next first touch faults there too), an effect of the machine that the 390 s of the
time domain pay once, as 1 %; the ratio with the cold leg in the mean is printed as well. The
ratio is given of wall clocks and of CPU seconds (user + system: less disturbed by the other jobs
of a shared machine than wall time). Both legs write their default outputs.
Prints and writes lann_ratio.md / .json, with the time domain's first harmonics of the last
period against lfd's (bench/td_harmonics.py); lann_ratio.md keeps the runs it held below the new one.
"""
import argparse, json, os, platform, shutil, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))
import td_harmonics  # noqa: E402


def timed(cmd, log):
    """Runs cmd under /usr/bin/time, its output to `log`: wall s, CPU s (user + sys), peak RSS KiB,
    and the 1-minute load average at its start."""
    load = os.getloadavg()[0]
    t0 = time.time()
    with open(log, "w") as out:
        p = subprocess.run(["/usr/bin/time", "-f", "TIME %U %S %M"] + cmd, stdout=out, stderr=subprocess.PIPE, text=True)
    wall = time.time() - t0
    if p.returncode != 0:
        sys.exit("failed: %s\n%s" % (" ".join(cmd), p.stderr[-2000:]))
    u, s, m = next(l.split()[1:] for l in p.stderr.splitlines() if l.startswith("TIME "))
    return dict(wall=wall, cpu=float(u) + float(s), user=float(u), sys=float(s), rss_kb=int(m), load=load)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results"))
    ap.add_argument("--scratch", default="/tmp/sdeu_lann_ratio")
    ap.add_argument("--steps", type=int, default=48)
    ap.add_argument("--periods", type=int, default=3)
    ap.add_argument("--amplitude", default="0.1")
    ap.add_argument("--no-sweep", action="store_true", help="leave out the 7-frequency sweep leg")
    a = ap.parse_args()
    sdeu, case, d = os.path.join(a.build, "sdeu"), os.path.join(ROOT, "cases", "lann_m082.opts"), a.scratch
    os.makedirs(d, exist_ok=True)
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    machine = "%s, %d cores, %s" % (cpu, os.cpu_count(), platform.node())
    if not os.path.exists(os.path.join(d, "steady.state")):
        timed([sdeu, "steady", case, "-output_dir", d, "-steady_write_vtk", "0"], os.path.join(d, "steady.log"))
    subprocess.run([sdeu, "grid", case, "-output_dir", d], stdout=subprocess.DEVNULL, check=True)
    t_start = time.time()
    # the checkout the run starts from (its heading names it)
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"], capture_output=True,
                           text=True).stdout.strip()
    lfd_cmd = [sdeu, "lfd", case, "-output_dir", d, "-lfd_k_red", "0.204", "-lfd_modes", "pitch"]
    td_cmd = [sdeu, "unsteady", case, "-output_dir", d, "-unsteady_amplitude", a.amplitude, "-unsteady_k_red", "0.204",
              "-unsteady_steps_per_period", str(a.steps), "-unsteady_periods", str(a.periods)]
    l0 = timed(lfd_cmd, os.path.join(d, "lfd0.log"))
    l1 = timed(lfd_cmd, os.path.join(d, "lfd1.log"))
    lf1 = json.load(open(os.path.join(d, "lfd.json")))["results"][0]
    td = timed(td_cmd, os.path.join(d, "unsteady.log"))
    l2 = timed(lfd_cmd, os.path.join(d, "lfd2.log"))
    lf = json.load(open(os.path.join(d, "lfd.json")))["results"][0]
    sweep_dir = os.path.join(d, "sweep")
    sweep_cmd = [sdeu, "lfd", case, "-output_dir", sweep_dir, "-lfd_modes", "pitch"]
    sw = None
    if not a.no_sweep:
        os.makedirs(sweep_dir, exist_ok=True)
        for f in ("steady.state", "grid.cache"):
            shutil.copy(os.path.join(d, f), sweep_dir)
        sw = timed(sweep_cmd, os.path.join(d, "sweep.log"))
        sw["frequencies"] = len(json.load(open(os.path.join(sweep_dir, "lfd.json")))["results"])
    end_load = os.getloadavg()[0]
    un, per = td_harmonics.harmonics(d)
    lfd_wall, lfd_cpu = (l1["wall"] + l2["wall"]) / 2, (l1["cpu"] + l2["cpu"]) / 2
    cold_cpu = (l0["cpu"] + l1["cpu"] + l2["cpu"]) / 3
    lcl, lcm = complex(*lf["CL"]), complex(*lf["CM"])
    cl, cm = per[-1]
    rel = lambda u, l: 100 * abs(u - l) / abs(l)
    md = ["# LANN wing, paper grid: time domain against one lfd frequency (%s, main at %s%s)"
          % (time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(t_start)), commit or "?", " with changes" if dirty else ""), "",
          "Machine: %s. Command: `python3 bench/lann_ratio.py` (all legs from the same steady state, "
          "one after the other: lfd (cold, not counted), lfd, time domain, lfd). 1-minute load average at the start "
          "of each leg and at the end: %.1f, %.1f, %.1f, %.1f, %.1f (2 cores, shared)."
          % (machine, l0["load"], l1["load"], td["load"], l2["load"], end_load),
          "", "| leg | command | wall s | CPU s (user + sys) | peak memory |", "|---|---|---|---|---|"]
    for name, r, cmd in (("lfd (cold, not counted)", l0, lfd_cmd), ("lfd (1st)", l1, lfd_cmd), ("time domain", td, td_cmd),
                         ("lfd (2nd)", l2, lfd_cmd)):
        md.append("| %s | `sdeu %s` | %.1f | %.1f (%.1f + %.2f) | %.2f GiB |"
                  % (name, " ".join(cmd[1:2] + ["cases/lann_m082.opts"] + cmd[5:]), r["wall"], r["cpu"], r["user"], r["sys"],
                     r["rss_kb"] / 2**20))
    md += ["", "Time domain: %d steps x %d periods at %s deg, %d inner Newton iterations, %d Krylov iterations, "
           "%d ILU factorizations. lfd: %d Krylov iterations (then %d), true residual %.1e."
           % (a.steps, a.periods, a.amplitude, un["newton_iterations"], un["linear_iterations"], un["pc_setups"],
              lf1["linear_iterations"], lf["linear_iterations"], lf["true_residual"]),
           "", "**Ratio time domain / one lfd frequency: %.0fx in wall clock, %.0fx in CPU time** (lfd: the mean of "
           "its two runs, %.1f s wall, %.1f s CPU); %.0fx in CPU time with the cold run in the mean (%.1f s)."
           % (td["wall"] / lfd_wall, td["cpu"] / lfd_cpu, lfd_wall, lfd_cpu, td["cpu"] / cold_cpu, cold_cpu) +
           " System time, mostly the first touch of memory (lfd's peak of %.2f GiB in %.1f s of CPU, the time "
           "domain's %.2f GiB in %.0f s), was %.2f s and %.2f s of the two lfd runs; in user time alone the ratio is %.0fx."
           % (l1["rss_kb"] / 2**20, l1["cpu"], td["rss_kb"] / 2**20, td["cpu"], l1["sys"], l2["sys"],
              td["user"] / ((l1["user"] + l2["user"]) / 2)),
           "", "| k 0.204, per rad | lfd | time domain (period %d) | difference |" % len(per), "|---|---|---|---|",
           "| C_L | %.4f%+.4fi | %.4f%+.4fi | %.2f %% |" % (lcl.real, lcl.imag, cl.real, cl.imag, rel(cl, lcl)),
           "| C_M | %.4f%+.4fi | %.4f%+.4fi | %.2f %% |" % (lcm.real, lcm.imag, cm.real, cm.imag, rel(cm, lcm))]
    if sw:
        n = sw["frequencies"]
        md += ["", "Sweep leg, `sdeu lfd cases/lann_m082.opts -lfd_modes pitch` (the case file's %d frequencies in one "
               "process, after the legs above; load %.1f at its start): %.1f s wall, %.1f s CPU, %.2f GiB; per frequency "
               "%.1f s wall, %.1f s CPU, so the time domain takes **%.0fx (wall) / %.0fx (CPU)** one frequency's share "
               "of a sweep." % (n, sw["load"], sw["wall"], sw["cpu"], sw["rss_kb"] / 2**20, sw["wall"] / n, sw["cpu"] / n,
                                td["wall"] * n / sw["wall"], td["cpu"] * n / sw["cpu"])]
    os.makedirs(a.out, exist_ok=True)
    # the new run on top; the runs already in the file are kept below it, the
    # previous newest one under an "Earlier run" heading (git keeps the rest)
    path = os.path.join(a.out, "lann_ratio.md")
    old = open(path).read().split("\n") if os.path.exists(path) else []
    if old and old[0].startswith("# "):
        old = ["## Earlier run (" + old[0][2:].split("(")[-1].rstrip(")") + ", the run before this one)"] + old[1:]
    open(path, "w").write("\n".join(md) + "\n" + ("\n" + "\n".join(old).rstrip("\n") + "\n" if old else ""))
    json.dump(dict(machine=machine, commit=commit, lfd_cold=l0, lfd=[l1, l2], unsteady=td, sweep=sw, lfd_result=lf, unsteady_result=un,
                   ratio_wall=td["wall"] / lfd_wall, ratio_cpu=td["cpu"] / lfd_cpu, ratio_cpu_with_cold=td["cpu"] / cold_cpu),
              open(os.path.join(a.out, "lann_ratio.json"), "w"), indent=1)
    print("\n".join(md))


if __name__ == "__main__":
    main()
