#!/usr/bin/env python3
"""One LANN lfd frequency, two builds alternating (A B A B ...), for speed work on a shared machine.

usage: python3 bench/lann_lfd_ab.py --a DIR --b DIR [--rounds 3] [--scratch /tmp/sdeu_lann_ab]
                                    [--steady FILE] [--k-red K] [--a-options "OPTS"] [-- extra sdeu options for B]

Runs `sdeu lfd cases/lann_m082.opts -lfd_k_red 0.204 -lfd_modes pitch -log_view` with the sdeu of
build A and of build B one after the other, `--rounds` times, each under /usr/bin/time, from one
steady state (--steady, else SCRATCH/steady.state, made by `sdeu steady` of build B when absent) in
an output directory of its own; both use this checkout's case file. Prints per run: the 1-minute
load average at its start, wall, user, system and CPU (user + system) seconds, peak memory, the
PCApply and MatMult seconds of -log_view, the Krylov iterations and C_L, C_M; then the mean CPU
seconds of each build. --a-options gives A options of its own (A and B may then be one build:
--a build --b build --a-options "-lfd_ilu_real_below 0" sets one option against the case file's);
--k-red another frequency (default 0.204).
"""
import argparse, json, os, re, shutil, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(build, d, extra, k_red):
    case = os.path.join(ROOT, "cases", "lann_m082.opts")
    load = os.getloadavg()[0]
    cmd = ["/usr/bin/time", "-f", "TIME %e %U %S %M", os.path.join(build, "sdeu"), "lfd", case, "-lfd_k_red", k_red,
           "-lfd_modes", "pitch", "-output_dir", d, "-log_view", ":" + os.path.join(d, "log_view.txt")] + extra
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit("failed: %s\n%s" % (" ".join(cmd), p.stderr[-2000:]))
    e, u, s, m = next(l.split()[1:] for l in p.stderr.splitlines() if l.startswith("TIME "))
    lv = open(os.path.join(d, "log_view.txt")).read()
    ev = lambda name: float(re.search(r"^%s\s+\d+\s+\S+\s+(\S+)" % name, lv, re.M).group(1))
    r = json.load(open(os.path.join(d, "lfd.json")))["results"][0]
    return dict(load=load, wall=float(e), user=float(u), sys=float(s), cpu=float(u) + float(s), rss=int(m) / 2**20,
                pcapply=ev("PCApply"), matmult=ev("MatMult"), its=r["linear_iterations"], CL=complex(*r["CL"]),
                CM=complex(*r["CM"]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--a", required=True, help="build directory A (the baseline)")
    ap.add_argument("--b", required=True, help="build directory B")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--scratch", default="/tmp/sdeu_lann_ab")
    ap.add_argument("--steady", help="a steady.state of the LANN case (default: SCRATCH/steady.state)")
    ap.add_argument("--k-red", default="0.204", help="the frequency (default 0.204)")
    ap.add_argument("--a-options", default="", help="sdeu options for A alone (blank-separated)")
    a, extra = ap.parse_known_args()
    extra = [x for x in extra if x != "--"]
    os.makedirs(a.scratch, exist_ok=True)
    steady = a.steady or os.path.join(a.scratch, "steady.state")
    if not os.path.exists(steady):
        subprocess.run([os.path.join(a.b, "sdeu"), "steady", os.path.join(ROOT, "cases", "lann_m082.opts"), "-output_dir",
                        a.scratch, "-steady_write_vtk", "0"], check=True, stdout=subprocess.DEVNULL)
    cpu = {"A": [], "B": []}
    for k in range(a.rounds):
        for label, build, ex in (("A", a.a, a.a_options.split()), ("B", a.b, extra)):
            d = os.path.join(a.scratch, label)
            os.makedirs(d, exist_ok=True)
            if os.path.abspath(steady) != os.path.abspath(os.path.join(d, "steady.state")):
                shutil.copy(steady, os.path.join(d, "steady.state"))
            r = run(build, d, ex, a.k_red)
            cpu[label].append(r["cpu"])
            print("%s load %4.1f  wall %6.2f  user %6.2f  sys %5.2f  CPU %6.2f  peak %.2f GiB  PCApply %5.2f  MatMult %5.2f"
                  "  its %d  C_L %.6f%+.6fi  C_M %.6f%+.6fi" % (label, r["load"], r["wall"], r["user"], r["sys"], r["cpu"],
                  r["rss"], r["pcapply"], r["matmult"], r["its"], r["CL"].real, r["CL"].imag, r["CM"].real, r["CM"].imag),
                  flush=True)
    for label in ("A", "B"):
        print("%s: mean CPU %.2f s over %d runs (%s)" % (label, sum(cpu[label]) / len(cpu[label]), len(cpu[label]),
                                                       ", ".join("%.2f" % c for c in cpu[label])))


if __name__ == "__main__":
    main()
