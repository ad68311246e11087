#!/usr/bin/env python3
"""The 3D section of the bench (issue 15): the LANN wing on the paper's C-H grid.

usage: python3 bench/lann_bench.py [--build build] [--out bench/results] [--steps 48] [--periods 3]
                                  [--inner-rtol 1e-2] [--pc-lag 1000]

Runs, one after the other, on this machine (named in the output):
  sdeu steady   cases/lann_m082.opts            (Newton steps, seconds, peak memory)
  sdeu lfd      cases/lann_m082.opts            (per k_red: Krylov iterations, seconds, s per iteration)
  sdeu unsteady cases/lann_m082.opts            (BDF2, --steps per period x --periods, 0.25 deg,
                                                 inner Newton to --inner-rtol, ILU refactored
                                                 every --pc-lag Newton iterations)
and prints the ratio of the time-domain run to one lfd frequency (k 0.204), measured side by
side in this run, and the time-domain first harmonics against lfd's. The step count and
the inner tolerance: bench/results/lann_m082/timedomain.txt (coarse LANN grid).
Writes lann_bench.md / .json.
"""
import argparse, json, os, platform, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


LOADS = []  # 1-minute load average at the start of each run (the machine is shared)


def timed(cmd, log=None):
    """Runs cmd under /usr/bin/time: wall seconds and peak RSS (KiB); its output to `log` if given
    (the progress lines of a long run, to follow it while it runs)."""
    LOADS.append(os.getloadavg()[0])
    t0 = time.time()
    out = open(log, "w") if log else subprocess.PIPE
    p = subprocess.run(["/usr/bin/time", "-f", "MAXRSS_KB %M"] + cmd, stdout=out, stderr=subprocess.PIPE, text=True)
    wall = time.time() - t0
    rss = [int(l.split()[1]) for l in p.stderr.splitlines() if l.startswith("MAXRSS_KB")]
    if p.returncode != 0:
        sys.exit("failed: %s\n%s" % (" ".join(cmd), p.stderr[-2000:]))
    return wall, (rss[-1] if rss else 0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results"))
    ap.add_argument("--scratch", default="/tmp/sdeu_lann_bench")
    ap.add_argument("--steps", type=int, default=48)
    ap.add_argument("--periods", type=int, default=3)
    ap.add_argument("--inner-rtol", default="1e-2")
    ap.add_argument("--pc-lag", default="1000")
    a = ap.parse_args()
    sdeu, case, d = os.path.join(a.build, "sdeu"), os.path.join(ROOT, "cases", "lann_m082.opts"), a.scratch
    os.makedirs(d, exist_ok=True)
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    machine = "%s, %d cores, %s" % (cpu, os.cpu_count(), platform.node())
    common = ["-output_dir", d, "-quiet"]
    w_s, m_s = timed([sdeu, "steady", case] + common + ["-steady_write_vtk", "0"])
    st = json.load(open(os.path.join(d, "steady.json")))
    w_l, m_l = timed([sdeu, "lfd", case] + common + ["-lfd_write_vtk", "0", "-lfd_write_cgns", "0"])
    lf = json.load(open(os.path.join(d, "lfd.json")))
    w_u, m_u = timed([sdeu, "unsteady", case, "-output_dir", d, "-unsteady_steps_per_period", str(a.steps),
                                                          "-unsteady_periods", str(a.periods),
                                                          "-unsteady_inner_rtol", a.inner_rtol,
                                                          "-unsteady_pc_lag", a.pc_lag],
                     log=os.path.join(d, "unsteady.log"))
    un = json.load(open(os.path.join(d, "unsteady.json")))
    cells = st["cells"]
    rows = []
    for r in lf["results"]:
        rows.append((r["k_red"], r["linear_iterations"], r["wall_seconds"], r["wall_seconds"] / max(1, r["linear_iterations"])))
    k204 = next(r for r in lf["results"] if abs(r["k_red"] - 0.204) < 1e-9)
    ratio = un["wall_seconds"] / k204["wall_seconds"]
    md = ["# LANN wing, paper grid (%d cells): steady, lfd, time domain (%s)" % (cells, time.strftime("%Y-%m-%d")),
          "", "Machine: %s. Command: `python3 bench/lann_bench.py`. Load average (1 min) at the start of "
          "steady, lfd, unsteady and at the end: %s (2 cores, shared: wall clock is disturbed)."
          % (machine, ", ".join("%.1f" % l for l in LOADS + [os.getloadavg()[0]])), "",
          "| run | result | wall s | peak memory | per cell |", "|---|---|---|---|---|",
          "| steady | %d Newton steps, |R|/|R0| %.1e, C_L %.4f C_D %.5f C_M %.4f | %.1f | %.2f GiB | %.1f KiB |"
          % (st["nonlinear_iterations"], st["residual_ratio"], st["CL"], st["CD"], st["CM"], w_s, m_s / 2**20, m_s / cells),
          "| lfd, %d frequencies | pitch | %.1f | %.2f GiB | %.1f KiB |" % (len(rows), w_l, m_l / 2**20, m_l / cells),
          "| unsteady, %d steps x %d periods | %d inner Newton its, %d Krylov its, %d ILU factorizations "
          "(-unsteady_inner_rtol %s -unsteady_pc_lag %s) | %.1f | %.2f GiB | %.1f KiB |"
          % (a.steps, a.periods, un["newton_iterations"], un["linear_iterations"], un["pc_setups"], a.inner_rtol,
             a.pc_lag, un["wall_seconds"], m_u / 2**20, m_u / cells),
          "", "| k_red | Krylov its | s | s per iteration |", "|---|---|---|---|"]
    md += ["| %g | %d | %.2f | %.3f |" % r for r in rows]
    md += ["", "Time domain / one lfd frequency (k 0.204, %.2f s): **%.0fx**." % (k204["wall_seconds"], ratio),
           "", "| k 0.204, per rad | lfd | time domain (last period) | difference |", "|---|---|---|---|"]
    for c in ("CL", "CM"):
        l, u = complex(*k204[c]), complex(*un[c])
        md.append("| %s | %.4f%+.4fi | %.4f%+.4fi | %.2f %% |" % (c, l.real, l.imag, u.real, u.imag, 100 * abs(u - l) / abs(l)))
    os.makedirs(a.out, exist_ok=True)
    open(os.path.join(a.out, "lann_bench.md"), "w").write("\n".join(md) + "\n")
    json.dump(dict(machine=machine, steady=st, lfd=lf["results"], unsteady=un, ratio=ratio,
                   peak_kb=dict(steady=m_s, lfd=m_l, unsteady=m_u)), open(os.path.join(a.out, "lann_bench.json"), "w"), indent=1)
    print("\n".join(md))


if __name__ == "__main__":
    main()
