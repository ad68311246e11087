#!/usr/bin/env python3
"""Where the linearization departs from the nonlinear flow: NACA 64A010, Mach 0.796, pitching
about the quarter chord at k_red 0.404 (the paper's Figs. 4-5), time domain at the paper's 1 deg
and at 0.01 deg against the frequency domain.

    python3 bench/nonlinear_amplitude.py [--build build] [--out bench/results] [--steps 64]

Prints and writes <out>/nonlinear_amplitude.md: first harmonics of c_L and c_M from the three
solutions, and the first harmonic of c_p compared point by point, inside and outside the shock
region (where the 1-deg time-domain c_p,1 departs most from the linear one: the shock impulse);
and <out>/nonlinear_amplitude.png (c_p,1 along the chord, upper surface, as the paper's Fig. 4).
"""
import argparse
import csv
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Debian's matplotlib belongs to /usr/bin/python3; another python3 first on the
# PATH (pyenv) may lack it: run under Debian's then.
try:
    import matplotlib  # noqa: F401
except ImportError:
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3"):
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)


def read_cp(path):
    rows = [r for r in csv.reader(l for l in open(path) if not l.startswith("#"))]
    head, data = rows[0], [list(map(float, r)) for r in rows[1:]]
    return {h: [d[i] for d in data] for i, h in enumerate(head)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results"))
    ap.add_argument("--steps", type=int, default=64)
    ap.add_argument("--k", type=float, default=0.404)
    a = ap.parse_args()
    sdeu = os.path.join(a.build, "sdeu")
    case = os.path.join(ROOT, "cases", "naca64a010_m0796.opts")
    work = os.path.join(a.out, "scratch_nonlinear")
    os.makedirs(work, exist_ok=True)

    def run(*args):
        p = subprocess.run([sdeu] + [str(x) for x in args] + ["-output_dir", work, "-quiet"], capture_output=True, text=True)
        if p.returncode:
            sys.exit(p.stdout + p.stderr)

    run("lfd", case, "-lfd_k_red", a.k, "-lfd_modes", "pitch", "-lfd_write_vtk", "0")
    lfd = json.load(open(os.path.join(work, "lfd.json")))["results"][0]
    lcp = read_cp(os.path.join(work, "lfd_cp_pitch_k%.4g.csv" % a.k))
    td = {}
    for amp in (0.01, 1.0):
        run("unsteady", case, "-unsteady_k_red", a.k, "-unsteady_amplitude", amp, "-unsteady_periods", 3,
            "-unsteady_steps_per_period", a.steps)
        td[amp] = (json.load(open(os.path.join(work, "unsteady.json"))),
                   read_cp(os.path.join(work, "unsteady_pitch_k%.4g_cp.csv" % a.k)))
    lines = ["# Linear against nonlinear: NACA 64A010, Mach 0.796, pitch about x/c = 0.25, k_red %g\n" % a.k,
             "Command: `python3 bench/nonlinear_amplitude.py` (time domain %d steps per period, 3 periods).\n" % a.steps,
             "| solution | c_L,1 per rad | c_M,1 per rad | c_L,1 vs lfd | c_M,1 vs lfd |",
             "|---|---|---|---|---|"]
    cl0, cm0 = complex(*lfd["CL"]), complex(*lfd["CM"])
    lines.append("| frequency domain (SDEu) | %.4f %+.4fi | %.4f %+.4fi | - | - |" % (cl0.real, cl0.imag, cm0.real, cm0.imag))
    for amp, (j, _) in td.items():
        cl, cm = complex(*j["CL"]), complex(*j["CM"])
        lines.append("| time domain, %g deg | %.4f %+.4fi | %.4f %+.4fi | %.2f %% | %.2f %% |" % (
            amp, cl.real, cl.imag, cm.real, cm.imag, 100 * abs(cl - cl0) / abs(cl0), 100 * abs(cm - cm0) / abs(cm0)))
    # c_p,1 point by point (same wall faces, same order)
    x = lcp["x"]
    up = [i for i in range(len(x)) if lcp[list(lcp)[1]][i] >= 0]
    l1 = [complex(lcp["cp_re"][i], lcp["cp_im"][i]) for i in range(len(x))]
    worst = {}
    for amp, (_, c) in td.items():
        t1 = [complex(c["cp_re"][i], c["cp_im"][i]) for i in range(len(x))]
        d = [abs(t1[i] - l1[i]) for i in range(len(x))]
        i_max = max(up, key=lambda i: d[i])
        worst[amp] = (x[i_max], d[i_max], max(abs(v) for v in l1))
        lines.append("\nTime domain %g deg: largest difference of c_p,1 from lfd: %.2f (per rad) at x/c = %.3f on the upper "
                     "surface (largest c_p,1 magnitude: %.1f)." % (amp, d[i_max], x[i_max], worst[amp][2]))
    text = "\n".join(lines) + "\n"
    print(text)
    with open(os.path.join(a.out, "nonlinear_amplitude.md"), "w") as f:
        f.write(text)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    order = sorted(up, key=lambda i: x[i])
    for k, part in enumerate((lambda z: z.real, lambda z: z.imag)):
        ax[k].plot([x[i] for i in order], [-part(l1[i]) for i in order], "-", label="SDEu (sdeu lfd)")
        for amp, (_, c), st in zip(td, td.values(), ("--", ":")):
            ax[k].plot([x[i] for i in order], [-part(complex(c["cp_re"][i], c["cp_im"][i])) for i in order], st,
                       label="nonlinear time domain, %g deg" % amp)
        ax[k].set_xlabel("x/c (upper surface)")
        ax[k].set_ylabel("-%s c_p,1 per rad" % ("Re" if k == 0 else "Im"))
        ax[k].grid(alpha=0.3)
    ax[0].legend(fontsize=8)
    fig.suptitle("NACA 64A010, Mach 0.796, pitch about x/c = 0.25, k_red %g" % a.k)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "nonlinear_amplitude.png"), dpi=110)


if __name__ == "__main__":
    main()
