#!/usr/bin/env python3
"""Steady Newton-Krylov robustness matrix: Newton steps, linear iterations and time per case.

    python3 bench/steady_robustness.py [--build build] [--out bench/results] [--quick] [--fine2]

Cases (the matrix of tests/cli/steady_robustness_long.sh):
  NACA 0012 (cases/naca0012_m05.opts) at Mach 0.5, 0.7, 0.8, 0.85, 0.9 x alpha 0, 1.25, 2, 4 deg, 180 x 30;
  NACA 0012 Mach 0.8 alpha 1.25 and NACA 64A010 Mach 0.796 on 720 x 120 (--fine2: also 1440 x 240);
  parabolic arc (cases/parabolic_m14.opts) at Mach 1.4 and 2.0 on its grid and twice as fine.
--quick: the paper grids only. Each case once (the sweep is the point, not the last digit of a time);
"steps" are the Newton steps on the grid asked for, "coarse" those of the grid-sequencing start
(coarsest first, each a quarter of the cells), "of them smoothed" the steps of the limiter continuation. Results: <out>/steady_robustness.md and .json.
Run it with --build of another build directory (e.g. of main) for the before/after comparison.
"""
import argparse
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
N12 = "cases/naca0012_m05.opts"
FINE = ["-grid_ni", "720", "-grid_nj", "120", "-grid_ni_wake", "80", "-grid_wall_spacing", "0.001"]
FINE2 = ["-grid_ni", "1440", "-grid_nj", "240", "-grid_ni_wake", "160", "-grid_wall_spacing", "0.0005"]


def cases(quick, fine2):
    out = []
    for m in ("0.5", "0.7", "0.8", "0.85", "0.9"):
        for a in ("0", "1.25", "2", "4"):
            out.append(("NACA 0012 M %s a %s" % (m, a), "paper", N12, ["-mach", m, "-alpha", a]))
    for m in ("1.4", "2.0"):
        out.append(("parabolic M %s" % m, "paper", "cases/parabolic_m14.opts", ["-mach", m]))
    if quick:
        return out
    for m in ("1.4", "2.0"):
        out.append(("parabolic M %s" % m, "2x", "cases/parabolic_m14.opts",
                    ["-mach", m, "-grid_ni", "240", "-grid_ni_airfoil", "120", "-grid_nj", "60"]))
    grids = [("720x120", FINE, ("0.001", "0.0025"))]
    if fine2:
        grids.append(("1440x240", FINE2, ("0.0005", "0.00125")))
    for name, g, (le, te) in grids:
        out.append(("NACA 0012 M 0.8 a 1.25", name, N12,
                    ["-mach", "0.8", "-alpha", "1.25"] + g + ["-grid_le_spacing", le, "-grid_te_spacing", te]))
        out.append(("NACA 64A010 M 0.796", name, "cases/naca64a010_m0796.opts", g))
    return out


def run(sdeu, scratch, case, extra):
    out = os.path.join(scratch, "case")
    for f in ("steady.json", "steady.unconverged.json"):
        if os.path.exists(os.path.join(out, f)):
            os.remove(os.path.join(out, f))
    t0 = time.time()
    p = subprocess.run([sdeu, "steady", os.path.join(ROOT, case), "-output_dir", out, "-quiet",
                        "-steady_write_vtk", "0"] + extra, capture_output=True, text=True)
    wall = time.time() - t0
    for f in ("steady.json", "steady.unconverged.json"):
        if os.path.exists(os.path.join(out, f)):
            return json.load(open(os.path.join(out, f))), wall, p
    return None, wall, p


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results"))
    ap.add_argument("--scratch", default="/tmp/sdeu_steady_robustness")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--fine2", action="store_true")
    args = ap.parse_args()
    sdeu = os.path.join(args.build, "sdeu")
    os.makedirs(args.scratch, exist_ok=True)
    header = ["case", "grid", "cells", "converged", "steps", "of them smoothed", "coarse steps", "linear its", "seconds",
              "|R|/|R0|"]
    rows, raw = [], []
    for label, grid, case, extra in cases(args.quick, args.fine2):
        j, wall, p = run(sdeu, args.scratch, case, extra)
        if j is None:
            rows.append([label, grid, "", "error", "", "", "", "%.1f" % wall, p.stderr.strip().splitlines()[-1:]])
            continue
        coarse = j.get("coarse_grids", [])
        row = [label, grid, j["cells"], "yes" if j["converged"] else "NO", j["nonlinear_iterations"],
               j.get("smoothed_limiter_iterations", "-"), "+".join(str(c["nonlinear_iterations"]) for c in coarse) or "-",
               j["linear_iterations"] + sum(c["linear_iterations"] for c in coarse), "%.2f" % j["wall_seconds"],
               "%.1e" % j["residual_ratio"]]
        rows.append(row)
        raw.append(dict(case=label, grid=grid, args=[case] + extra, json=j, wall=wall))
        print(" | ".join(str(c) for c in row), flush=True)
    widths = [max(len(str(h)), *(len(str(r[i])) for r in rows)) for i, h in enumerate(header)]
    md = ["| " + " | ".join(str(h).ljust(w) for h, w in zip(header, widths)) + " |",
          "|" + "|".join("-" * (w + 2) for w in widths) + "|"]
    md += ["| " + " | ".join(str(c).ljust(w) for c, w in zip(r, widths)) + " |" for r in rows]
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "steady_robustness.md"), "w") as f:
        f.write("# Steady robustness matrix (%s, %s)\n\n" % (sdeu, time.strftime("%Y-%m-%d")) + "\n".join(md) + "\n")
    with open(os.path.join(args.out, "steady_robustness.json"), "w") as f:
        json.dump(raw, f, indent=1)
    print("\n".join(md))


if __name__ == "__main__":
    sys.exit(main())
