#!/usr/bin/env python3
"""First harmonics of C_L and C_M of `sdeu unsteady` runs, period by period, against lfd.

usage: python3 bench/td_harmonics.py LFD.json RUN_DIR [RUN_DIR ...] [--ref RUN_DIR]

For each RUN_DIR (an -output_dir of sdeu unsteady: unsteady.json and the load history
unsteady_<mode>_k<k>_history.csv), prints the inner counts (Newton and Krylov iterations,
ILU factorizations, Jacobian assemblies, seconds) and per period the first harmonics per
radian, as sdeu's own Fourier analysis of the last period (samples n P + 1 .. (n + 1) P), with
their relative differences from lfd; with --ref, also the last period's difference from that
run (the effect of an inner tolerance, say).
"""
import argparse, cmath, csv, glob, json, math


def harmonics(d):
    j = json.load(open(d + "/unsteady.json"))
    A = math.radians(j["amplitude"]) if j.get("amplitude_units") == "deg" else j["amplitude"]
    P = j["steps_per_period"]
    hist = glob.glob(d + "/unsteady_*_history.csv")[0]
    rows = [r for r in csv.reader(open(hist)) if r and not r[0].startswith("#")][1:]
    rows = [list(map(float, r)) for r in rows]
    t = [r[0] for r in rows]
    om = 2 * math.pi / (t[P] - t[0])
    per = []
    for n in range((len(rows) - 1) // P):
        idx = range(n * P + 1, (n + 1) * P + 1)
        per.append([sum(rows[k][c] * cmath.exp(-1j * om * t[k]) for k in idx) * 2 / P / (-1j * A) for c in (2, 4)])
    return j, per


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("lfd")
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--ref")
    a = ap.parse_args()
    k = json.load(open(a.runs[0] + "/unsteady.json"))["k_red"]
    lf = next(r for r in json.load(open(a.lfd))["results"] if abs(r["k_red"] - k) < 1e-9)  # the runs' k_red
    lfd = [complex(*lf["CL"]), complex(*lf["CM"])]
    print("lfd k %g: CL %.4f%+.4fi  CM %.4f%+.4fi" % (lf["k_red"], lfd[0].real, lfd[0].imag, lfd[1].real, lfd[1].imag))
    ref = harmonics(a.ref)[1][-1] if a.ref else None
    for d in a.runs:
        j, per = harmonics(d)
        print("%s: %d steps/period x %d, amplitude %g, inner rtol %g, pc_lag %s, operator %s: Newton %d, Krylov %d, "
              "ILU %s, assemblies %s, %.1f s" % (d, j["steps_per_period"], j["periods"], j["amplitude"], j["inner_rtol"],
                                                j.get("pc_lag"), j.get("operator"), j["newton_iterations"],
                                                j["linear_iterations"], j.get("pc_setups"), j.get("jacobian_assemblies"),
                                                j["wall_seconds"]))
        for n, h in enumerate(per):
            print("  period %d: CL %.4f%+.4fi (%.2f %%)  CM %.4f%+.4fi (%.2f %%)" %
                  (n + 1, h[0].real, h[0].imag, 100 * abs(h[0] - lfd[0]) / abs(lfd[0]),
                   h[1].real, h[1].imag, 100 * abs(h[1] - lfd[1]) / abs(lfd[1])))
        if ref:
            print("  last period against %s: CL %.1e, CM %.1e" %
                  (a.ref, abs(per[-1][0] - ref[0]) / abs(ref[0]), abs(per[-1][1] - ref[1]) / abs(ref[1])))


if __name__ == "__main__":
    main()
