#!/usr/bin/env python3
"""Wing figures of an sdeu run on a 3D grid (the LANN figures of Kreiselmaier &
Laschka 2000, Figs. 8, 10, 11; Fig. 9, c_L and c_M against k_red, is
plot_results.py's loads_<mode>.png).

Usage:
    python3 scripts/plot_wing.py OUTPUT_DIR [--title TEXT] [--k_red K] [--dcp D]

plot_results.py calls it for 3D results.  Reads from OUTPUT_DIR (files of
src/cli/wing_sections.hpp):
    steady_surface_cp.csv          x, y, z, upper, cp per wall face
    steady_sections.csv            eta, x_c, x, z, upper, cp
    lfd_sections_<mode>_k<k>.csv   eta, x_c, x, z, upper, cp_mean, cp_re, cp_im
    steady.json, lfd.json          conditions, section chords and loads
and writes:
    wing_cp_upper.png              upper-surface steady c_p contours on the planform,
                                   spacing --dcp (0.025, Fig. 8), triangulated
    wing_sections_steady.png       steady c_p at each station (Fig. 10/11, top)
    wing_sections_<mode>_k<k>.png  Re and Im of the first-harmonic c_p at each station,
                                   with the steady c_p, for the k_red nearest --k_red
                                   (0.204, the paper's) of each mode (Figs. 10, 11), and
                                   the time domain's (unsteady_<mode>_k<k>_sections.csv,
                                   mean and first harmonic) as markers when present
Headless (Agg).  Exit status: 0 on success (missing inputs skip their figure),
2 on usage errors, 3 on a malformed input file.
"""

import argparse
import glob
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_results as pr  # noqa: E402  (shared readers and the Plotter)

PROG = "plot_wing.py"
SECTIONS_RE = re.compile(r"^lfd_sections_(.+)_k([-+0-9.eE]+)\.csv$")


def read_table(path, names):
    header, rows, comments = pr.read_csv_table(path)
    if not rows:
        raise pr.InputError("%s: no data rows" % path)
    return dict(zip(names, pr.columns(header, rows, path, names)))


def stations(table):
    """{eta: {'upper': [(x_c, row index)...], 'lower': [...]}} sorted by x_c."""
    out = {}
    for i, (eta, xc, up) in enumerate(zip(table["eta"], table["x_c"], table["upper"])):
        side = "upper" if up > 0.5 else "lower"
        out.setdefault(eta, {"upper": [], "lower": []})[side].append((xc, i))
    for s in out.values():
        for side in s:
            s[side].sort()
    return out


def section_info(hdr, eta):
    """The section entry of steady.json / lfd.json at station eta, or {}."""
    if isinstance(hdr, dict):
        for s in hdr.get("sections", []) or []:
            if isinstance(s, dict) and abs(float(s.get("eta", -1)) - eta) < 1e-12:
                return s
    return {}


def plot_planform_cp(P, surf, dcp, cond, steady_hdr):
    import numpy as np
    import matplotlib.tri as mtri
    up = [i for i, u in enumerate(surf["upper"]) if u > 0.5]
    if len(up) < 3:
        P.skip("wing_cp_upper.png", "fewer than 3 upper-surface faces")
        return
    x = np.array([surf["x"][i] for i in up])
    y = np.array([surf["y"][i] for i in up])
    cp = np.array([surf["cp"][i] for i in up])
    if np.ptp(y) <= 1e-9 * max(np.ptp(x), 1e-300):
        P.skip("wing_cp_upper.png", "the wall faces lie at one span station (a one-layer extrusion): "
               "no planform to contour")
        return
    plt = P.plt
    # planform rows: the first and last face centre of each span row (the
    # outline), interpolated in y between rows
    rows = {}
    for xk, yk in zip(x, y):
        key = round(float(yk), 9)
        lo_x, hi_x = rows.get(key, (xk, xk))
        rows[key] = (min(lo_x, xk), max(hi_x, xk))
    ys = np.array(sorted(rows))
    le = np.interp(y, ys, [rows[v][0] for v in ys])
    te = np.interp(y, ys, [rows[v][1] for v in ys])
    # triangulated in the chord fraction and span fraction, where the faces
    # form a near-regular lattice (in (x, y) a swept, tapered wing with few
    # span rows gives slivers across the rows), drawn in (x, y)
    frac = (x - le) / np.where(te > le, te - le, 1.0)
    span = (y - ys[0]) / max(ys[-1] - ys[0], 1e-300)
    tri = mtri.Triangulation(x, y, mtri.Triangulation(frac, span).triangles)
    lo, hi = np.floor(cp.min() / dcp) * dcp, np.ceil(cp.max() / dcp) * dcp
    levels = np.arange(lo, hi + 0.5 * dcp, dcp)
    fig, ax = plt.subplots(figsize=(8, 6.5))
    cs = ax.tricontour(tri, cp, levels=levels, cmap="jet", linewidths=0.8)
    fig.colorbar(cs, ax=ax, label="$c_p$ (lines every %.3g)" % dcp)
    ax.plot([rows[v][0] for v in ys], ys, "k-", lw=0.8)
    ax.plot([rows[v][1] for v in ys], ys, "k-", lw=0.8)
    for eta in sorted({float(e) for e in (s.get("eta") for s in (steady_hdr or {}).get("sections", []) or [])
                       if e is not None}):
        s = section_info(steady_hdr, eta)
        if "y" in s:
            ax.axhline(float(s["y"]), color="0.5", lw=0.7, ls=":")
            ax.text(float(s["x_te"]), float(s["y"]), "  y/s = %.4g" % eta, fontsize=8, va="bottom", color="0.3")
    ax.set_xlabel("x")
    ax.set_ylabel("y (span)")
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.2)
    top = P.suptitle(fig, cond, "steady upper-surface $c_p$, $\\Delta c_p$ = %.3g" % dcp)
    fig.tight_layout(rect=(0, 0, 1, top))
    P.save(fig, "wing_cp_upper.png")


def plot_sections_steady(P, sec, cond, steady_hdr):
    st = stations(sec)
    n = len(st)
    fig, axes = P.plt.subplots(n, 1, figsize=(7.5, 3.6 * n), squeeze=False)
    for ax, eta in zip(axes[:, 0], sorted(st)):
        for side, style, color in (("upper", "-", "C0"), ("lower", "--", "C3")):
            pts = st[eta][side]
            ax.plot([p[0] for p in pts], [sec["cp"][i] for _, i in pts], style, color=color, lw=1.4,
                    marker=".", ms=3, label=side)
        ax.invert_yaxis()
        ax.axhline(0.0, color="k", lw=0.5)
        info = section_info(steady_hdr, eta)
        extra = ""
        if "cl" in info:
            extra = ", $c_l$ = %.4g, $c_m$ = %.4g" % (float(info["cl"]), float(info["cm"]))
        ax.set_title("y/s = %.4g%s" % (eta, extra), fontsize=9)
        ax.set_ylabel("$c_p$ (negative up)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel("x/c (local chord)")
    top = P.suptitle(fig, cond, "steady pressure at the wing stations")
    fig.tight_layout(rect=(0, 0, 1, top))
    P.save(fig, "wing_sections_steady.png")


def plot_sections_harmonic(P, sec, stem, ktxt, cond, unit, lfd_hdr, tdom=None):
    """`tdom`: the time domain's section c_p at the same mode and k_red, drawn as markers."""
    st = stations(sec)
    ts = stations(tdom) if tdom else {}
    etas = sorted(st)
    fig, axes = P.plt.subplots(3, len(etas), figsize=(5.2 * len(etas), 9.5), squeeze=False, sharex=True)
    for col, eta in enumerate(etas):
        for row, (key, lab) in enumerate((("cp_mean", "steady $c_p$"), ("cp_re", "Re $\\tilde c_p$"),
                                          ("cp_im", "Im $\\tilde c_p$"))):
            ax = axes[row, col]
            for side, style, color in (("upper", "-", "C0"), ("lower", "--", "C3")):
                pts = st[eta][side]
                ax.plot([p[0] for p in pts], [sec[key][i] for _, i in pts], style, color=color, lw=1.3,
                        marker=".", ms=2.5, label=side)
                tp = ts.get(eta, {}).get(side, [])
                if tp:
                    ax.plot([p[0] for p in tp], [tdom[key][i] for _, i in tp], "o", mfc="none", color=color,
                            ms=3.5, mew=0.7, label=side + ", time domain")
            ax.invert_yaxis()
            ax.axhline(0.0, color="k", lw=0.5)
            ax.grid(True, alpha=0.3)
            if col == 0:
                ax.set_ylabel(lab + ("" if row == 0 else "  [%s]" % unit) + "\n(negative up)", fontsize=9)
            if row == 0:
                ax.set_title("y/s = %.4g" % eta, fontsize=10)
                ax.legend(fontsize=8)
        axes[-1, col].set_xlabel("x/c (local chord)")
    top = P.suptitle(fig, cond, "first-harmonic pressure, %s, $k_{red}$ = %s" % (stem, ktxt))
    fig.tight_layout(rect=(0, 0, 1, top))
    P.save(fig, "wing_sections_%s_k%s.png" % (stem, ktxt))


def plot_wing(P, outdir, k_target=0.204, dcp=0.025):
    """The wing figures into P (a plot_results.Plotter); raises InputError."""
    steady_hdr = lfd_hdr = None
    p = os.path.join(outdir, "steady.json")
    if os.path.exists(p):
        steady_hdr = pr.load_json(p)
    p = os.path.join(outdir, "lfd.json")
    if os.path.exists(p):
        lfd_hdr = pr.load_json(p)
    cond = pr.conditions(lfd_hdr, steady_hdr)
    p = os.path.join(outdir, "steady_surface_cp.csv")
    if os.path.exists(p):
        plot_planform_cp(P, read_table(p, ["x", "y", "z", "upper", "cp"]), dcp, cond, steady_hdr)
    else:
        P.skip("wing_cp_upper.png", "no steady_surface_cp.csv")
    p = os.path.join(outdir, "steady_sections.csv")
    if os.path.exists(p):
        plot_sections_steady(P, read_table(p, ["eta", "x_c", "upper", "cp"]), cond, steady_hdr)
    else:
        P.skip("wing_sections_steady.png", "no steady_sections.csv")
    per_mode = {}
    for path in glob.glob(os.path.join(outdir, "lfd_sections_*.csv")):
        m = SECTIONS_RE.match(os.path.basename(path))
        if not m:
            continue
        try:
            per_mode.setdefault(m.group(1), []).append((float(m.group(2)), m.group(2), path))
        except ValueError:
            continue
    if not per_mode:
        P.skip("wing_sections_<mode>_k<k>.png", "no lfd_sections_*.csv")
    for stem, items in sorted(per_mode.items()):
        kval, ktxt, path = min(items, key=lambda t: abs(t[0] - k_target))
        names = ["eta", "x_c", "upper", "cp_mean", "cp_re", "cp_im"]
        sec = read_table(path, names)
        p_td = os.path.join(outdir, "unsteady_%s_k%s_sections.csv" % (stem, ktxt))
        tdom = read_table(p_td, names) if os.path.exists(p_td) else None
        plot_sections_harmonic(P, sec, stem, ktxt, cond, pr.unit_of(stem), lfd_hdr, tdom)


def main(argv):
    ap = argparse.ArgumentParser(prog=PROG, description="Wing figures of an sdeu 3D run (PNG) into OUTPUT_DIR.")
    ap.add_argument("output_dir", metavar="OUTPUT_DIR")
    ap.add_argument("--title", default="")
    ap.add_argument("--k_red", type=float, default=0.204, help="reduced frequency of the c_p harmonics figure")
    ap.add_argument("--dcp", type=float, default=0.025, help="contour spacing of the planform c_p")
    args = ap.parse_args(argv)
    if not os.path.isdir(args.output_dir):
        pr.fail("%s is not a directory" % args.output_dir, 2)
    if not args.dcp > 0:
        pr.fail("--dcp %r must be positive" % args.dcp, 2)
    matplotlib, plt = pr._import_matplotlib()
    P = pr.Plotter(args.output_dir, args.title, plt, matplotlib)
    try:
        plot_wing(P, args.output_dir, args.k_red, args.dcp)
    except pr.InputError as e:
        sys.stderr.write("%s: error: %s\n" % (PROG, e))
        return 3
    P.report()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
