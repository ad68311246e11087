#!/usr/bin/env python3
"""The time-domain check of the flutter speed (issue 17, Deliver 7): Isogai's case A section
(cases/isogai_a.opts) at one Mach number on a coarse C-grid. `sdeu flutter` gives the p-k flutter
speed V_f on that grid; `sdeu unsteady -unsteady_aeroelastic true` releases the section from a
small pitch at 0.97 V_f and 1.03 V_f (and at V_f), and the measured growth rate and frequency of
the response are compared with the p-k eigenvalue of the flutter branch at the same speed, mapped
by BDF2 (the eigenvalue the discrete time march shows, flutter_time_integration.hpp).

    python3 bench/aeroelastic_response.py [--build build] [--out bench/results] [--mach 0.6]
        [--steps 64] [--periods 8] [--pitch 0.05] [--grid "-grid_ni 120 ..."]

Writes <out>/aeroelastic_response[_TAG].md (the table) and <out>/aeroelastic_response[_TAG].png
(alpha(t) at the lowest and highest speed). bench/results has the Mach 0.6 run (no tag) and
`--mach 0.8 --pitch 0.01 --factors 0.97,1.03 --tag m08`.
"""
import argparse
import cmath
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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from nonlinear_amplitude import read_cp as read_history  # noqa: E402  (a solver CSV as columns)

COARSE = "-grid_ni 120 -grid_ni_wake 16 -grid_nj 20 -grid_le_spacing 0.008 -grid_band_spacing 0.016 -grid_wall_spacing 0.008"


def bdf2_image(lam, dt):
    """ln(z)/dt, z the principal root of BDF2 on y' = lam y (flutter_time_integration.hpp)"""
    z = 1.0 / (2.0 - cmath.sqrt(1.0 + 2.0 * lam * dt))
    return cmath.log(z) / dt


def branch_eigenvalue(branch, v):
    """p = (g/2 + i) w of a p-k branch at speed index v, linear between the computed speeds"""
    s, w, g = branch["speed_index"], branch["frequency_ratio"], branch["damping"]
    for i in range(len(s) - 1):
        if s[i] <= v <= s[i + 1]:
            f = (v - s[i]) / (s[i + 1] - s[i])
            wi, gi = w[i] + f * (w[i + 1] - w[i]), g[i] + f * (g[i + 1] - g[i])
            return complex(0.5 * gi * wi, wi)
    raise SystemExit("speed index %g outside the p-k sweep" % v)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results"))
    ap.add_argument("--mach", type=float, default=0.6)
    ap.add_argument("--steps", type=int, default=64, help="time steps per 2 pi / omega_alpha")
    ap.add_argument("--periods", type=int, default=8, help="periods of 2 pi / omega_alpha marched")
    ap.add_argument("--pitch", type=float, default=0.05, help="initial pitch, degrees")
    ap.add_argument("--grid", default=COARSE)
    ap.add_argument("--factors", default="0.97,1.0,1.03")
    ap.add_argument("--tag", default="", help="suffix of the output files (aeroelastic_response_TAG.md, .png)")
    ap.add_argument("--reuse", action="store_true", help="keep the results of an earlier run in the scratch directory")
    a = ap.parse_args()
    sdeu = os.path.join(a.build, "sdeu")
    case = os.path.join(ROOT, "cases", "isogai_a.opts")
    suffix = "_" + a.tag if a.tag else ""
    work = os.path.join(a.out, "scratch_aeroelastic" + suffix)
    os.makedirs(work, exist_ok=True)
    grid = a.grid.split()

    def run(out, *args):
        if a.reuse and os.path.exists(os.path.join(out, "flutter.json" if args[0] == "flutter" else "unsteady.json")):
            return 0.0
        cmd = [sdeu] + [str(x) for x in args] + grid + ["-mach", a.mach, "-output_dir", out, "-quiet"]
        p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
        if p.returncode:
            sys.exit(" ".join(map(str, cmd)) + "\n" + p.stdout + p.stderr)

    fl_dir = os.path.join(work, "flutter")
    run(fl_dir, "flutter", case, "-flutter_mach", a.mach, "-flutter_speeds", 2000, "-flutter_plots", "false")
    fl = json.load(open(os.path.join(fl_dir, "flutter.json")))
    pt = fl["points"][0]
    vf = pt["speed_index"]
    branch = fl["machs"][0]["branches"][pt["branch"]]
    dtau = 2 * cmath.pi / a.steps
    rows, hist = [], {}
    for fac in [float(x) for x in a.factors.split(",")]:
        v = fac * vf
        out = os.path.join(work, "v%.2f" % fac)
        # the steady state of the flutter run's Mach number (same grid and flow)
        os.makedirs(out, exist_ok=True)
        src = os.path.join(fl_dir, "mach_%g" % a.mach, "steady.state")
        if os.path.exists(src):
            with open(src, "rb") as f, open(os.path.join(out, "steady.state"), "wb") as g:
                g.write(f.read())
        run(out, "unsteady", case, "-unsteady_aeroelastic", "true", "-unsteady_speed_index", "%.10g" % v,
                   "-unsteady_initial_pitch", a.pitch, "-unsteady_periods", a.periods,
                   "-unsteady_steps_per_period", a.steps)
        j = json.load(open(os.path.join(out, "unsteady.json")))
        hist[fac] = read_history(os.path.join(out, "unsteady_aeroelastic_history.csv"))
        p_pk = branch_eigenvalue(branch, v)
        p_d = bdf2_image(p_pk, dtau)
        r = j["response"]
        rows.append((fac, v, p_pk, p_d, r, j, j["wall_seconds"]))
    lines = ["# Aeroelastic time domain against p-k: Isogai's case A, Mach %g\n" % a.mach,
             "Command: `python3 bench/aeroelastic_response.py --mach %g --steps %d --periods %d --pitch %g "
             "--factors %s%s --grid \"%s\"` (case `cases/isogai_a.opts`, %s steps per 2π/ω_α, released at α = %g° at rest)."
             % (a.mach, a.steps, a.periods, a.pitch, a.factors, " --tag " + a.tag if a.tag else "", a.grid, a.steps,
                a.pitch),
             "",
             "p-k on the same grid and Mach (`sdeu flutter`, %.0f s): V_f = %.5f, ω_f/ω_α = %.4f, k_f = %.4f, branch %d."
             % (fl["machs"][0]["seconds_total"], vf, pt["frequency_ratio"], pt["k_red"], pt["branch"]),
             "",
             "Growth rate Re p and frequency Im p = ω/ω_α of the response (α(t), matrix pencil fit from period 1 on) "
             "against the p-k eigenvalue of the flutter branch at the same speed, and that eigenvalue mapped by "
             "BDF2 at the time step (`bdf2_image`):",
             "",
             "| V / V_f | speed index | p-k Re p | p-k Re p, BDF2 | measured Re p | p-k ω/ω_α, BDF2 | measured ω/ω_α | "
             "log decrement | grows | coupling its / step (max) | Newton its / step | wall s |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for fac, v, p_pk, p_d, r, j, t_td in rows:
        lines.append("| %.2f | %.5f | %.5f | %.5f | %.5f | %.4f | %.4f | %.4f | %s | %.2f (%d) | %.2f | %.0f |" % (
            fac, v, p_pk.real, p_d.real, r["growth_rate"], p_d.imag, r["frequency_ratio"], r["log_decrement"],
            "yes" if r["growing"] else "no", j["coupling_iterations"] / j["steps"], j["coupling_iterations_max"],
            j["newton_iterations"] / j["steps"], t_td))
    # where the growth rate crosses zero: measured (linear between the speeds
    # that bracket it) and p-k's BDF2 image (on the p-k sweep's speeds)
    def crossing(vs, gs):
        for i in range(len(vs) - 1):
            if gs[i] < 0 <= gs[i + 1]:
                return vs[i] + (vs[i + 1] - vs[i]) * (-gs[i]) / (gs[i + 1] - gs[i])
        return None
    v_td = crossing([r[1] for r in rows], [r[4]["growth_rate"] for r in rows])
    sv = [v for v in branch["speed_index"] if 0.9 * vf <= v <= 1.1 * vf]
    v_pk = crossing(sv, [bdf2_image(branch_eigenvalue(branch, v), dtau).real for v in sv])
    if v_td and v_pk:
        lines.append("\nGrowth rate zero (flutter): measured V = %.5f = %.4f V_f (linear between the speeds); the BDF2 "
                     "image of p-k's eigenvalue at V = %.5f = %.4f V_f (p-k itself: V_f)." % (v_td, v_td / vf, v_pk, v_pk / vf))
    lines.append("Solver seconds (`wall_seconds`) on the shared 2-core machine, other jobs running.")
    lines.append("\nLargest contraction factor of the coupling fixed point (ratio of successive changes of the "
                 "structural state within a step): %.2e; tolerance %g." % (
                     max(j["coupling_contraction_max"] for *_, j, _ in rows), rows[0][5]["coupling_tol"]))
    text = "\n".join(lines) + "\n"
    print(text)
    with open(os.path.join(a.out, "aeroelastic_response%s.md" % suffix), "w") as f:
        f.write(text)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(9, 4))
    for fac, st in ((min(hist), "-"), (max(hist), "-")):
        h = hist[fac]
        ax.plot(h["tau"], h["alpha_deg"], st, lw=1, label="V = %.2f V_f" % fac)
    ax.set_xlabel("ω_α t")
    ax.set_ylabel("α (deg)")
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title("Isogai case A, Mach %g: free response from α = %g°, V_f = %.4f (p-k)" % (a.mach, a.pitch, vf))
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "aeroelastic_response%s.png" % suffix), dpi=110)


if __name__ == "__main__":
    main()
