#!/usr/bin/env python3
"""C_L of the NACA 0012 against the far-field distance, with and without the
point-vortex far field (physics/farfield_vortex.hpp), on the paper's C-grid
(cases/naca0012_m05.opts: 180 x 30 cells), Mach 0.5 and 0.8, alpha 1.25 deg.
Reference: Vassberg & Jameson (2010), grid-converged Euler with the far field
at ~150 chords: C_L 0.1798 (Mach 0.5) and 0.352 (Mach 0.8, their finest O-grids).

    python3 bench/farfield_study.py [--build build] [--out bench/results]

Writes <out>/farfield.md.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REFERENCE = {"0.5": 0.1798, "0.8": 0.352}
DISTANCES = (10, 20, 50, 150)


def steady_cl(sdeu, mach, farfield, vortex, work):
    out = os.path.join(work, "m%s_f%d_%s" % (mach, farfield, vortex))
    cmd = [sdeu, "steady", os.path.join(ROOT, "cases", "naca0012_m05.opts"), "-mach", mach, "-alpha", "1.25",
           "-grid_farfield", str(farfield), "-farfield_vortex", vortex, "-quiet", "-steady_write_vtk", "0",
           "-output_dir", out]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "steady.json")) as f:
        j = json.load(f)
    if not j["converged"]:
        sys.exit("not converged: " + " ".join(cmd))
    return j["CL"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results"))
    a = ap.parse_args()
    sdeu = os.path.join(a.build, "sdeu")
    lines = ["# C_L against the far-field distance (NACA 0012, alpha 1.25 deg, 180 x 30 C-grid)", "",
             "`python3 bench/farfield_study.py`; reference: Vassberg & Jameson (2010), far field at ~150 chords.", "",
             "| Mach | far field (chords) | C_L, free stream | C_L, point vortex | vortex vs reference |",
             "|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as work:
        for mach in ("0.5", "0.8"):
            for d in DISTANCES:
                plain, vortex = steady_cl(sdeu, mach, d, "false", work), steady_cl(sdeu, mach, d, "true", work)
                lines.append("| %s | %d | %.5f | %.5f | %+.2f %% |" % (
                    mach, d, plain, vortex, 100.0 * (vortex / REFERENCE[mach] - 1.0)))
                print(lines[-1], flush=True)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "farfield.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
