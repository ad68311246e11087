#!/usr/bin/env python3
"""Plot the results of an sdeu run (steady, lfd, unsteady) as PNG figures.

Usage:
    python3 scripts/plot_results.py OUTPUT_DIR [--title TEXT] [--reference FILE.json ...]

Reads only the files the solver writes into OUTPUT_DIR:
    steady.json (or steady.unconverged.json), steady_cp.csv, steady_history.csv,
    lfd.json, lfd_cp_<mode>_k<k>.csv, unsteady*.json, pseudo_time.json
and writes into OUTPUT_DIR (figures in the style of Kreiselmaier & Laschka 2000):
    loads_<mode>.png         Re/Im of the first harmonic of c_L and c_M vs k_red
    cp_steady.png            steady c_p, upper and lower surface
    cp_<mode>_k<k>.png       Re/Im of the first-harmonic c_p, with the steady c_p
    cp_<mode>_all.png        all frequencies of a mode overlaid (when more than one)
    convergence.png          steady residual history, linear iterations per lfd solve
    wing_*.png               3D: planform c_p contours and c_p at the wing stations (plot_wing.py)

Reference curves (--reference, repeatable) are JSON files
    {"label": str, "mode": "pitch", "k_red": [...], "CL": [[re, im], ...], "CM": [[re, im], ...]}
(CL or CM may be missing); they are drawn as dashed lines on loads_<mode>.png.

Time-domain files (unsteady*.json: mode, k_red, amplitude, CL [re, im], CM [re, im], ...)
are taken to hold first harmonics per unit mode amplitude, the lfd convention; a file
that says "per_unit_amplitude": false is divided by its amplitude (degrees for pitch
and flap, chords for plunge) first.

Missing optional inputs skip their figure (with a message).  Exit status: 0 on
success, 2 on usage errors or when OUTPUT_DIR has neither steady.json nor lfd.json,
3 when an input file is malformed.
"""

import argparse
import csv
import glob
import json
import math
import os
import re
import sys
import tempfile

PROG = "plot_results.py"
DPI = 120       # of every figure, drawn and saved
PNG_Z_RLE = 3   # zlib.Z_RLE, Pillow's compress_type


def _import_matplotlib():
    """Import matplotlib with the Agg backend.  When the python3 on PATH lacks it
    (e.g. a pyenv interpreter) but Debian's /usr/bin/python3 has it, re-run there."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return matplotlib, plt
    except ImportError:
        system = "/usr/bin/python3"
        here = os.path.realpath(sys.executable or "")
        if (os.path.exists(system) and os.path.realpath(system) != here
                and not os.environ.get("SDEU_PLOT_REEXEC")):
            os.environ["SDEU_PLOT_REEXEC"] = "1"
            # the script that was run (plot_wing.py imports this module)
            os.execv(system, [system, os.path.abspath(sys.argv[0])] + sys.argv[1:])
        sys.stderr.write("%s: error: matplotlib is not available for %s "
                         "(install Debian's python3-matplotlib)\n" % (PROG, sys.executable))
        sys.exit(2)


class InputError(Exception):
    """A malformed input file."""


def fail(msg, code):
    sys.stderr.write("%s: error: %s\n" % (PROG, msg))
    sys.exit(code)


# ----------------------------------------------------------------------------
# reading and validating the solver's files

def load_json(path):
    try:
        with open(path, "r", encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise InputError("malformed JSON in %s: %s" % (path, e))
    except UnicodeDecodeError as e:
        raise InputError("%s is not UTF-8 text: %s" % (path, e))


def num(v, path, what):
    """A JSON number (null, the solver's non-finite, becomes nan)."""
    if v is None:
        return float("nan")
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise InputError("%s: %s should be a number, got %r" % (path, what, v))
    return float(v)


def cplx(v, path, what):
    """[re, im] -> complex (null entries become nan)."""
    if v is None:
        return complex(float("nan"), float("nan"))
    if not isinstance(v, list) or len(v) != 2:
        raise InputError("%s: %s should be [re, im], got %r" % (path, what, v))
    return complex(num(v[0], path, what + "[0]"), num(v[1], path, what + "[1]"))


def first_harmonic(v, path, what):
    """[re, im], or a list of harmonics [[re, im], ...] (first one taken)."""
    if isinstance(v, list) and v and isinstance(v[0], list):
        return cplx(v[0], path, what + "[0]")
    return cplx(v, path, what)


def need(d, key, path, where=""):
    if not isinstance(d, dict) or key not in d:
        raise InputError("%s: missing key '%s'%s" % (path, key, where))
    return d[key]


def mode_stem(name):
    """The file-name stem of a mode (the solver drops ':...' from file:PATH)."""
    return str(name).split(":", 1)[0]


def k_tag(k):
    return "%.4g" % k


def read_results(path):
    """lfd.json or pseudo_time.json -> (header dict, list of result dicts)."""
    d = load_json(path)
    if not isinstance(d, dict):
        raise InputError("%s: top level should be an object" % path)
    res = need(d, "results", path)
    if not isinstance(res, list):
        raise InputError("%s: 'results' should be a list" % path)
    out = []
    for n, r in enumerate(res):
        where = " in results[%d]" % n
        if not isinstance(r, dict):
            raise InputError("%s: results[%d] should be an object" % (path, n))
        e = {
            "mode": str(need(r, "mode", path, where)),
            "k_red": num(need(r, "k_red", path, where), path, "results[%d].k_red" % n),
            "CL": cplx(need(r, "CL", path, where), path, "results[%d].CL" % n),
            "CM": cplx(need(r, "CM", path, where), path, "results[%d].CM" % n),
        }
        if "linear_iterations" in r:
            e["linear_iterations"] = num(r["linear_iterations"], path, "results[%d].linear_iterations" % n)
        if "wall_seconds" in r:
            e["wall_seconds"] = num(r["wall_seconds"], path, "results[%d].wall_seconds" % n)
        out.append(e)
    modes = d.get("modes")
    if modes is not None and not isinstance(modes, list):
        raise InputError("%s: 'modes' should be a list" % path)
    return d, out


def read_unsteady(path):
    d = load_json(path)
    if not isinstance(d, dict):
        raise InputError("%s: top level should be an object" % path)
    e = {
        "mode": str(need(d, "mode", path)),
        "k_red": num(need(d, "k_red", path), path, "k_red"),
        "CL": first_harmonic(need(d, "CL", path), path, "CL"),
        "CM": first_harmonic(need(d, "CM", path), path, "CM") if "CM" in d else complex(float("nan"), float("nan")),
        "file": os.path.basename(path),
    }
    if d.get("per_unit_amplitude", True) is False:
        a = num(need(d, "amplitude", path), path, "amplitude")
        if mode_stem(e["mode"]) in ("pitch", "flap"):
            a = math.radians(a)
        if a == 0 or not math.isfinite(a):
            raise InputError("%s: amplitude %r cannot normalize the harmonics" % (path, d.get("amplitude")))
        e["CL"] /= a
        e["CM"] /= a
    return e


def read_reference(path):
    d = load_json(path)
    if not isinstance(d, dict):
        raise InputError("%s: top level should be an object" % path)
    ks = need(d, "k_red", path)
    if not isinstance(ks, list):
        raise InputError("%s: 'k_red' should be a list" % path)
    ref = {
        "label": str(d.get("label", os.path.basename(path))),
        "mode": str(d.get("mode", "pitch")),
        "k_red": [num(k, path, "k_red[%d]" % i) for i, k in enumerate(ks)],
    }
    for key in ("CL", "CM"):
        if key in d and d[key] is not None:
            vals = d[key]
            if not isinstance(vals, list) or len(vals) != len(ks):
                raise InputError("%s: '%s' should be a list of %d [re, im] pairs" % (path, key, len(ks)))
            ref[key] = [cplx(v, path, "%s[%d]" % (key, i)) for i, v in enumerate(vals)]
    if "CL" not in ref and "CM" not in ref:
        raise InputError("%s: has neither 'CL' nor 'CM'" % path)
    return ref


def read_csv_table(path):
    """A solver CSV: '#' comment lines, a header, numeric rows -> (columns, rows, comments)."""
    comments, lines = [], []
    with open(path, "r", encoding="utf-8", errors="replace") as f:
        for lineno, line in enumerate(f, start=1):
            s = line.strip()
            if not s:
                continue
            if s.startswith("#"):
                comments.append(s.lstrip("#").strip())
            else:
                lines.append((lineno, s))
    if not lines:
        raise InputError("%s: no header line" % path)
    header = [h.strip() for h in next(csv.reader([lines[0][1]]))]
    rows = []
    for lineno, text in lines[1:]:
        row = next(csv.reader([text]))
        if len(row) != len(header):
            raise InputError("%s: line %d has %d fields, the header has %d" % (path, lineno, len(row), len(header)))
        try:
            rows.append([float(v) for v in row])
        except ValueError:
            raise InputError("%s: line %d is not numeric: %s" % (path, lineno, text))
    return header, rows, comments


def columns(header, rows, path, names):
    out = []
    for name in names:
        alts = name if isinstance(name, tuple) else (name,)
        for a in alts:
            if a in header:
                i = header.index(a)
                out.append([r[i] for r in rows])
                break
        else:
            raise InputError("%s: no column %s (header: %s)" % (path, " or ".join(alts), ",".join(header)))
    return out


# ----------------------------------------------------------------------------
# surface splitting

def split_surfaces(x, y, *vals):
    """Upper and lower surface, each sorted by x: by the sign of y (the vertical
    coordinate) when the points have both signs, else by the order of the points
    (the solver lists one surface, then the other)."""
    n = len(x)
    idx = list(range(n))
    ymax = max((abs(v) for v in y), default=0.0)
    xr = (max(x) - min(x)) if n else 1.0
    if ymax > 1e-9 * max(xr, 1e-30) and any(v > 0 for v in y) and any(v < 0 for v in y):
        up = [i for i in idx if y[i] >= 0]
        lo = [i for i in idx if y[i] < 0]
    else:
        # by order: split where the x sequence turns around, else in halves
        turn = None
        for i in range(1, n - 1):
            if (x[i] - x[i - 1]) * (x[i + 1] - x[i]) < 0:
                turn = i + 1
                break
        cut = turn if turn is not None else n // 2
        up, lo = idx[:cut], idx[cut:]

    def pick(sel):
        sel = sorted(sel, key=lambda i: x[i])
        return [[x[i] for i in sel]] + [[v[i] for i in sel] for v in vals]

    return pick(up), pick(lo)


# ----------------------------------------------------------------------------
# figures

class Plotter:
    def __init__(self, outdir, title, plt, matplotlib):
        self.outdir = outdir
        self.title = title
        self.plt = plt
        self.mpl = matplotlib
        self.written = []
        self.skipped = []

    def save(self, fig, name, keep=False):
        """Writes fig as OUTPUT_DIR/name (atomically); keep: leave it open to be drawn again."""
        path = os.path.join(self.outdir, name)
        fd, tmp = tempfile.mkstemp(prefix="." + name + ".", suffix=".tmp", dir=self.outdir)
        try:
            with os.fdopen(fd, "wb") as f:
                # dpi: the figure's own (DPI), so the renderer of tight_layout's text measurements is
                # the one that draws (matplotlib caches text metrics per renderer); zlib's run-length
                # strategy: lossless like the default, less time encoding (most of a figure is one
                # colour) for slightly larger files
                fig.savefig(f, format="png", dpi=DPI, pil_kwargs={"compress_type": PNG_Z_RLE})
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
        finally:
            if not keep:
                self.plt.close(fig)
        self.written.append(path)

    def report(self):
        print("wrote %d figure(s):" % len(self.written))
        for w in self.written:
            print("  " + w)

    def skip(self, name, why):
        self.skipped.append((name, why))
        print("skipped %s: %s" % (name, why))

    def suptitle(self, fig, *lines):
        """Title lines (the --title first, empty ones dropped); returns the figure
        fraction left below them for the axes."""
        lines = [l for l in (self.title,) + lines if l]
        if lines:
            fig.suptitle("\n".join(lines), fontsize=11)
        h = fig.get_size_inches()[1]
        return 1.0 - (0.06 + 0.19 * len(lines)) / h


def unit_of(mode):
    m = mode_stem(mode)
    if m in ("pitch", "flap"):
        return "per rad"
    if m == "plunge":
        return "per unit h/c"
    return "per unit mode amplitude"


def conditions(*dicts):
    """'M = 1.4, α = 0°' from the first dict that has them."""
    for d in dicts:
        if isinstance(d, dict) and "mach" in d:
            s = "M$_\\infty$ = %.4g" % float(d["mach"])
            if "alpha_deg" in d and d["alpha_deg"] is not None:
                s += ", $\\alpha_0$ = %.4g°" % float(d["alpha_deg"])
            if d.get("case"):
                s = "%s: %s" % (d["case"], s)
            return s
    return ""


REF_STYLES = [("0.3", "--"), ("C4", (0, (6, 2))), ("C5", (0, (3, 1, 1, 1))), ("C8", (0, (8, 3, 2, 3)))]


def k_axis(ax, ks):
    """k_red axis from 0 (a single frequency otherwise gets a meaningless range)."""
    ks = [k for k in ks if math.isfinite(k)]
    if ks and min(ks) >= 0:
        kmax = max(ks)
        ax.set_xlim((-0.03 * kmax, 1.06 * kmax) if kmax > 0 else (-0.03, 1.0))


def axis_text(hdr, station):
    """Where an axis lies: the lfd's pitch_axis and moment_axis are stations in
    c_ref from the reference leading edge (the root's on a wing), which is x/c
    only on an airfoil of unit chord with its leading edge at x = 0."""
    s = float(station)
    if float(hdr.get("ref_leading_edge_x", 0.0)) == 0.0 and float(hdr.get("ref_chord", 1.0)) == 1.0:
        return "x/c = %.4g" % s
    return "x = x$_{LE}$ + %.4g c$_{ref}$" % s


def plot_loads(P, mode, lfd_hdr, lfd, pseudo, unsteady, refs, cond):
    plt = P.plt
    unit = unit_of(mode)
    stem = mode_stem(mode)
    mine = lambda lst: [e for e in lst if e["mode"] == mode or mode_stem(e["mode"]) == stem]
    L = sorted(mine(lfd), key=lambda e: e["k_red"])
    T = sorted(mine(unsteady), key=lambda e: e["k_red"])
    S = sorted(mine(pseudo), key=lambda e: e["k_red"])
    R = [r for r in refs if r["mode"] == mode or mode_stem(r["mode"]) == stem]
    max_n = max(len(L), len(T), len(S), 1)
    ms = 6 if max_n <= 20 else (4 if max_n <= 60 else 2.5)

    hdr = lfd_hdr or {}
    m_axis = hdr.get("moment_axis")
    kdef = str(hdr.get("k_red_definition", "ω c / U_inf")).replace("$", r"\$")
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5), sharex=True)
    panels = [("CL", "real", axes[0][0], "Re"), ("CL", "imag", axes[0][1], "Im"),
              ("CM", "real", axes[1][0], "Re"), ("CM", "imag", axes[1][1], "Im")]
    for key, part, ax, lab in panels:
        get = (lambda z: z.real) if part == "real" else (lambda z: z.imag)
        sym = "c_{L,1}" if key == "CL" else "c_{M,1}"
        for n, r in enumerate(R):
            if key in r:
                few = len(r["k_red"]) <= 15
                ax.plot(r["k_red"], [get(z) for z in r[key]], linestyle=REF_STYLES[n % len(REF_STYLES)][1],
                        color=REF_STYLES[n % len(REF_STYLES)][0], lw=1.3, marker="." if few else None,
                        label=r["label"])
        if L:
            ax.plot([e["k_red"] for e in L], [get(e[key]) for e in L], "-o", color="C0", ms=ms, lw=1.5,
                    label="SDEu (linearized, frequency domain)")
        if S:
            ax.plot([e["k_red"] for e in S], [get(e[key]) for e in S], "x", color="C3", ms=ms + 2, mew=1.8,
                    label="pseudo time")
        if T:
            ax.plot([e["k_red"] for e in T], [get(e[key]) for e in T], "s", mfc="none", mec="C2", ms=ms + 3,
                    mew=1.6, label="nonlinear time domain")
        ylabel = "%s $%s$  [%s]" % (lab, sym, unit)
        if key == "CM" and m_axis is not None:
            ylabel = "%s $%s$  [%s, about %s]" % (lab, sym, unit, axis_text(hdr, m_axis))
        ax.set_ylabel(ylabel, fontsize=9)
        k_axis(ax, [e["k_red"] for e in L + S + T] + [k for r in R for k in r["k_red"]])
        ax.grid(True, alpha=0.3)
        ax.axhline(0.0, color="k", lw=0.6)
    for ax in axes[1]:
        ax.set_xlabel("reduced frequency k$_{red}$ = %s" % kdef.replace("omega", "ω").replace("U_inf", "U$_\\infty$"),
                      fontsize=9)
    handles, labels = axes[0][0].get_legend_handles_labels()
    for ax in axes.flat:
        h, l = ax.get_legend_handles_labels()
        for hh, ll in zip(h, l):
            if ll not in labels:
                handles.append(hh)
                labels.append(ll)
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 4), fontsize=9, frameon=False)
    what = "first harmonic of lift and moment, %s mode" % mode
    if hdr.get("pitch_axis") is not None and stem == "pitch":
        what += " about " + axis_text(hdr, hdr["pitch_axis"])
    top = P.suptitle(fig, cond, what)
    fig.tight_layout(rect=(0, 0.05, 1, top))
    P.save(fig, "loads_%s.png" % stem)


def surface_plot(ax, up, lo, ypos, label_up="upper", label_lo="lower", color="C0", marker_only=False, lw=1.4):
    style_u = "." if marker_only else "-"
    style_l = "." if marker_only else "--"
    ax.plot(up[0], up[ypos], style_u, color=color, lw=lw, ms=3, label=label_up)
    ax.plot(lo[0], lo[ypos], style_l, color=color if marker_only else "C3", lw=lw, ms=3, label=label_lo)


def read_steady_cp(path):
    header, rows, comments = read_csv_table(path)
    if not rows:
        raise InputError("%s: no data rows" % path)
    x, y, cp = columns(header, rows, path, ["x", ("y", "z"), "cp"])
    return {"x": x, "y": y, "cp": cp, "3d": "z" in header and "y" not in header, "comments": comments}


def plot_cp_steady(P, d, cond, steady_hdr):
    threed, comments = d["3d"], d["comments"]
    up, lo = split_surfaces(d["x"], d["y"], d["cp"])
    fig, ax = P.plt.subplots(figsize=(7.5, 5))
    if threed:
        ax.plot(up[0], up[1], ".", color="C0", ms=3, label="upper (z ≥ 0), all span stations")
        ax.plot(lo[0], lo[1], ".", color="C3", ms=3, label="lower (z < 0), all span stations")
    else:
        ax.plot(up[0], up[1], "-", color="C0", lw=1.6, label="upper surface")
        ax.plot(lo[0], lo[1], "--", color="C3", lw=1.6, label="lower surface")
    ax.invert_yaxis()
    ax.set_xlabel("x/c")
    ax.set_ylabel("$c_p$   (negative up)")
    ax.grid(True, alpha=0.3)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.legend(fontsize=9)
    what = "steady surface pressure"
    if steady_hdr:
        what += ", $c_L$ = %.4g, $c_D$ = %.4g" % (float(steady_hdr.get("CL", float("nan")) or float("nan")),
                                                   float(steady_hdr.get("CD", float("nan")) or float("nan")))
    notes = [c for c in comments if "NOT CONVERGED" in c.upper()]
    if notes:
        what += "   [%s]" % notes[0]
    top = P.suptitle(fig, cond, what)
    fig.tight_layout(rect=(0, 0, 1, top))
    P.save(fig, "cp_steady.png")


CP_RE = re.compile(r"^lfd_cp_(.+)_k([-+0-9.eE]+)\.csv$")


def read_lfd_cp(path):
    header, rows, comments = read_csv_table(path)
    if not rows:
        raise InputError("%s: no data rows" % path)
    x, y, cpm, cre, cim = columns(header, rows, path, ["x", ("y", "z"), "cp_mean", "cp_re", "cp_im"])
    return {"x": x, "y": y, "mean": cpm, "re": cre, "im": cim, "3d": "z" in header and "y" not in header,
            "comments": comments}


class HarmonicFigure:
    """The figure of one first-harmonic c_p file, built once and redrawn for
    the next file with new line data and labels: creating the axes and their
    ticks is most of a new figure's cost (0.23 against 0.09 s per figure on
    the 64A010's 14 files)."""

    PANELS = ((1, "steady $c_p$"), (2, "Re $c_{p,1}$  [%s]"), (3, "Im $c_{p,1}$  [%s]"))

    def __init__(self, P, marker_only):
        plt = P.plt
        self.P = P
        self.marker_only = marker_only
        self.fig = fig = plt.figure(figsize=(8, 8.5))
        gs = fig.add_gridspec(3, 1, height_ratios=[1.0, 2.0, 2.0], hspace=0.12)
        a0 = fig.add_subplot(gs[0])
        a1 = fig.add_subplot(gs[1], sharex=a0)
        a2 = fig.add_subplot(gs[2], sharex=a0)
        self.axes = (a0, a1, a2)
        self.lines = []
        empty = ([], [], [], [])
        for ax in self.axes:
            surface_plot(ax, empty, empty, 0, marker_only=marker_only, lw=1.2 if ax is a0 else 1.5)
            self.lines.append(ax.get_lines()[-2:])
            ax.invert_yaxis()
            ax.grid(True, alpha=0.3)
            ax.axhline(0.0, color="k", lw=0.6)
        for ax in (a0, a1):
            plt.setp(ax.get_xticklabels(), visible=False)
        a2.set_xlabel("x/c")
        self.first = True

    def draw(self, d, stem, ktxt, known, cond, unit):
        up, lo = split_surfaces(d["x"], d["y"], d["mean"], d["re"], d["im"])
        for ax, (l_up, l_lo), (pos, lab) in zip(self.axes, self.lines, self.PANELS):
            l_up.set_data(up[0], up[pos])
            l_lo.set_data(lo[0], lo[pos])
            ax.relim()
            ax.autoscale_view()
            ax.set_ylabel((lab % unit if "%s" in lab else lab) + "\n(negative up)", fontsize=9)
        if self.first:
            self.axes[1].legend(fontsize=9, loc="best")
            self.first = False
        what = "first-harmonic surface pressure, %s mode, k$_{red}$ = %s" % (stem, ktxt)
        stale = "" if known else "(k not in lfd.json: this file is left from an earlier run)"
        top = self.P.suptitle(self.fig, cond, what, stale)
        self.fig.subplots_adjust(left=0.14, right=0.97, top=top, bottom=0.07)
        self.P.save(self.fig, "cp_%s_k%s.png" % (stem, ktxt), keep=True)

    def close(self):
        self.P.plt.close(self.fig)


def plot_cp_harmonics(P, items, known, cond, units):
    """One figure per first-harmonic c_p file, all drawn on one reused figure."""
    figs = {}
    for stem, kval, ktxt, d in items:
        f = figs.get(d["3d"])
        if f is None:
            f = figs[d["3d"]] = HarmonicFigure(P, d["3d"])
        f.draw(d, stem, ktxt, (stem, ktxt) in known, cond, units.get(stem, unit_of(stem)))
    for f in figs.values():
        f.close()


def plot_cp_overview(P, stem, items, cond, unit):
    """All frequencies of one mode: upper and lower surface, colour = k_red."""
    plt = P.plt
    items = sorted(items, key=lambda t: t[0])
    ks = [k for k, _ in items]
    kmin, kmax = min(ks), max(ks)
    cmap = P.mpl.colormaps["viridis"] if hasattr(P.mpl, "colormaps") else plt.get_cmap("viridis")
    norm = P.mpl.colors.Normalize(vmin=kmin, vmax=kmax if kmax > kmin else kmin + 1.0)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
    lw = 1.4 if len(items) <= 8 else (1.0 if len(items) <= 20 else 0.7)
    for k, d in items:
        up, lo = split_surfaces(d["x"], d["y"], d["re"], d["im"])
        c = cmap(norm(k))
        st = "." if d["3d"] else "-"
        axes[0][0].plot(up[0], up[1], st, color=c, lw=lw, ms=2)
        axes[0][1].plot(up[0], up[2], st, color=c, lw=lw, ms=2)
        axes[1][0].plot(lo[0], lo[1], st, color=c, lw=lw, ms=2)
        axes[1][1].plot(lo[0], lo[2], st, color=c, lw=lw, ms=2)
    for (i, j), lab in {(0, 0): "upper: Re $c_{p,1}$", (0, 1): "upper: Im $c_{p,1}$",
                        (1, 0): "lower: Re $c_{p,1}$", (1, 1): "lower: Im $c_{p,1}$"}.items():
        ax = axes[i][j]
        ax.invert_yaxis()
        ax.set_ylabel("%s  [%s]\n(negative up)" % (lab, unit), fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.axhline(0.0, color="k", lw=0.6)
    for ax in axes[1]:
        ax.set_xlabel("x/c")
    sm = P.mpl.cm.ScalarMappable(norm=norm, cmap=cmap)
    sm.set_array([])
    what = "first-harmonic surface pressure, %s mode, %d frequencies" % (stem, len(items))
    top = P.suptitle(fig, cond, what)
    fig.tight_layout(rect=(0, 0, 0.9, top))
    cax = fig.add_axes([0.915, 0.1, 0.018, top - 0.16])
    cb = fig.colorbar(sm, cax=cax)
    cb.set_label("k$_{red}$")
    if len(ks) <= 12:
        cb.set_ticks(ks)
        cb.set_ticklabels([k_tag(k) for k in ks])
    P.save(fig, "cp_%s_all.png" % stem)


def steady_history(outdir, steady_hdr):
    """[(iteration, residual, cfl)] from steady*.json's history, else steady_history.csv."""
    if steady_hdr and isinstance(steady_hdr.get("history"), list) and steady_hdr["history"]:
        src = steady_hdr.get("_file", "steady.json")
        out = []
        for n, h in enumerate(steady_hdr["history"]):
            it = num(need(h, "iteration", src, " in history[%d]" % n), src, "history[%d].iteration" % n)
            r = num(need(h, "residual", src, " in history[%d]" % n), src, "history[%d].residual" % n)
            cfl = num(h.get("cfl"), src, "history[%d].cfl" % n) if "cfl" in h else float("nan")
            out.append((it, r, cfl))
        return out, src
    path = os.path.join(outdir, "steady_history.csv")
    if os.path.exists(path):
        header, rows, _ = read_csv_table(path)
        it, r = columns(header, rows, path, ["iteration", "residual"])
        cfl = columns(header, rows, path, ["cfl"])[0] if "cfl" in header else [float("nan")] * len(it)
        return list(zip(it, r, cfl)), "steady_history.csv"
    return [], None


def plot_convergence(P, hist, src, steady_hdr, lfd, pseudo, cond):
    lin = [e for e in lfd if "linear_iterations" in e]
    plin = [e for e in pseudo if "linear_iterations" in e]
    if not hist and not lin and not plin:
        P.skip("convergence.png", "no steady history and no lfd linear iterations")
        return
    npan = (1 if hist else 0) + (1 if (lin or plin) else 0)
    fig, axes = P.plt.subplots(1, npan, figsize=(6.2 * npan, 4.8), squeeze=False)
    axes = list(axes[0])
    if hist:
        ax = axes.pop(0)
        it = [h[0] for h in hist]
        r = [h[1] if h[1] > 0 else float("nan") for h in hist]
        ax.semilogy(it, r, "-o", color="C0", ms=4, label="nonlinear residual")
        r0 = steady_hdr.get("residual_initial") if steady_hdr else None
        if isinstance(r0, (int, float)) and r0 > 0:
            ax.semilogy([0] + it[:1], [r0] + r[:1], ":", color="C0")
            ax.semilogy([0], [r0], "o", color="C0", ms=4, mfc="none")
        ax.set_xlabel("Newton iteration")
        ax.set_ylabel("residual norm")
        ax.grid(True, which="both", alpha=0.3)
        cfl = [h[2] for h in hist]
        if any(math.isfinite(c) and c > 0 for c in cfl):
            ax2 = ax.twinx()
            ax2.semilogy(it, cfl, "--", color="C1", lw=1.2, label="CFL")
            ax2.set_ylabel("CFL", color="C1")
            ax2.tick_params(axis="y", colors="C1")
            h1, l1 = ax.get_legend_handles_labels()
            h2, l2 = ax2.get_legend_handles_labels()
            ax.legend(h1 + h2, l1 + l2, fontsize=9, loc="upper right")
        else:
            ax.legend(fontsize=9)
        t = "steady solve (%s)" % src
        if steady_hdr and steady_hdr.get("converged") is False:
            t += " — NOT CONVERGED"
        ax.set_title(t, fontsize=10)
    if lin or plin:
        ax = axes.pop(0)
        modes = []
        for e in lin + plin:
            if e["mode"] not in modes:
                modes.append(e["mode"])
        for n, m in enumerate(modes):
            L = sorted([e for e in lin if e["mode"] == m], key=lambda e: e["k_red"])
            S = sorted([e for e in plin if e["mode"] == m], key=lambda e: e["k_red"])
            if L:
                ax.plot([e["k_red"] for e in L], [e["linear_iterations"] for e in L], "-o", color="C%d" % n, ms=5,
                        label="lfd, %s" % m)
            if S:
                ax.plot([e["k_red"] for e in S], [e["linear_iterations"] for e in S], "x--", color="C%d" % n,
                        ms=7, label="pseudo time, %s" % m)
        ax.set_xlabel("k$_{red}$")
        k_axis(ax, [e["k_red"] for e in lin + plin])
        ax.set_ylabel("linear (Krylov) iterations per solve")
        ax.set_ylim(bottom=0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=9)
        ax.set_title("frequency-domain solves", fontsize=10)
    top = P.suptitle(fig, cond + " — convergence" if cond else "convergence")
    fig.tight_layout(rect=(0, 0, 1, top))
    P.save(fig, "convergence.png")


# ----------------------------------------------------------------------------
# drawing the figures in parallel

def plot_workers():
    """Processes that draw figures: SDEU_PLOT_JOBS, else the usable cores (at most 4)."""
    env = os.environ.get("SDEU_PLOT_JOBS")
    if env:
        try:
            return max(1, int(env))
        except ValueError:
            fail("SDEU_PLOT_JOBS=%r is not a whole number" % env, 2)
    try:
        n = len(os.sched_getaffinity(0))
    except AttributeError:
        n = os.cpu_count() or 1
    return max(1, min(n, 4))


def run_jobs(P, jobs, workers):
    """Runs the drawing functions `jobs` [(estimated seconds, function)], split
    over `workers` processes forked after matplotlib's import (each figure is
    independent; the split balances the estimates, largest first). The
    figures are reported in the order of `jobs`; a worker that fails makes the
    whole run fail with its exit status."""
    workers = min(workers, len(jobs))
    first = list(P.written)  # drawn before (run_report.py: the steady figures)
    if workers <= 1 or not hasattr(os, "fork"):
        for _, job in jobs:
            job()
        return
    groups, load = [[] for _ in range(workers)], [0.0] * workers
    for n in sorted(range(len(jobs)), key=lambda n: -jobs[n][0]):
        w = load.index(min(load))
        groups[w].append(n)
        load[w] += jobs[n][0]

    def run_group(group):
        out = {}
        for n in sorted(group):
            before = len(P.written)
            jobs[n][1]()
            out[n] = P.written[before:]
        return out

    sys.stdout.flush()
    children = []
    for group in groups[1:]:
        r, w = os.pipe()
        pid = os.fork()
        if pid == 0:  # a worker: draw, send the names of the files written, exit
            os.close(r)
            code = 0
            try:
                payload = json.dumps(run_group(group)).encode()
                with os.fdopen(w, "wb") as f:
                    f.write(payload)
            except SystemExit as e:
                code = e.code if isinstance(e.code, int) else 1
            except BaseException:
                import traceback
                traceback.print_exc()
                code = 1
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code)
        os.close(w)
        children.append((pid, r))
    written = run_group(groups[0])
    failed = 0
    for pid, r in children:
        with os.fdopen(r, "rb") as f:
            data = f.read()
        _, status = os.waitpid(pid, 0)
        code = os.waitstatus_to_exitcode(status) if hasattr(os, "waitstatus_to_exitcode") else (status >> 8)
        if code:
            failed = failed or code
            continue
        written.update({int(k): v for k, v in json.loads(data.decode()).items()})
    if failed:
        sys.exit(failed if failed > 0 else 1)
    P.written = first + [p for n in sorted(written) for p in written[n]]


# ----------------------------------------------------------------------------

def main(argv, part="all", drawn=None):
    """part: "all" the figures; "steady" only those of the steady state, from its files alone (other
    files may still be being written), into the list `drawn`; "rest" all but those, `drawn` put first
    in the report (scripts/run_report.py draws the steady ones while the lfd stage runs)."""
    steady_only = part == "steady"
    ap = argparse.ArgumentParser(prog=PROG, description="Plot sdeu results (PNG) into OUTPUT_DIR.")
    ap.add_argument("output_dir", metavar="OUTPUT_DIR")
    ap.add_argument("--title", default="", help="text put above every figure's own title")
    ap.add_argument("--reference", action="append", default=[], metavar="FILE.json",
                    help="theory/experiment curve file (repeatable)")
    args = ap.parse_args(argv)
    outdir = args.output_dir
    if not os.path.isdir(outdir):
        fail("%s is not a directory" % outdir, 2)

    p_steady = os.path.join(outdir, "steady.json")
    p_unconv = os.path.join(outdir, "steady.unconverged.json")
    p_lfd = os.path.join(outdir, "lfd.json")
    if not os.path.exists(p_steady) and not os.path.exists(p_lfd):
        fail("%s has neither steady.json nor lfd.json: nothing to plot (run 'sdeu steady' or 'sdeu lfd' "
             "with this output directory first)" % outdir, 2)

    # read and check every input before drawing anything
    try:
        steady_hdr = None
        for path, name in ((p_steady, "steady.json"), (p_unconv, "steady.unconverged.json")):
            if not os.path.exists(path):
                continue
            if name == "steady.unconverged.json" and steady_hdr is not None \
                    and os.path.getmtime(p_unconv) <= os.path.getmtime(p_steady):
                continue  # an older failed run; steady.json is the newer result
            steady_hdr = load_json(path)
            if not isinstance(steady_hdr, dict):
                raise InputError("%s: top level should be an object" % path)
            steady_hdr["_file"] = name
        lfd_hdr, lfd = (None, [])
        if os.path.exists(p_lfd) and not steady_only:
            lfd_hdr, lfd = read_results(p_lfd)
        pseudo = []
        p_pseudo = os.path.join(outdir, "pseudo_time.json")
        if os.path.exists(p_pseudo) and not steady_only:
            _, pseudo = read_results(p_pseudo)
        unsteady = []
        for p in [] if steady_only else sorted(glob.glob(os.path.join(outdir, "unsteady*.json"))):
            e = read_unsteady(p)
            # the solver writes unsteady.json (latest run) and unsteady_<mode>_k<k>.json: keep one of equal points
            if not any(u["mode"] == e["mode"] and u["k_red"] == e["k_red"] and u["CL"] == e["CL"]
                       and (u["CM"] == e["CM"] or (math.isnan(u["CM"].real) and math.isnan(e["CM"].real)))
                       for u in unsteady):
                unsteady.append(e)
        refs = []
        for r in args.reference:
            if not os.path.exists(r):
                fail("reference file %s does not exist" % r, 2)
            refs.append(read_reference(r))
        p_cp = os.path.join(outdir, "steady_cp.csv")
        steady_cp = read_steady_cp(p_cp) if os.path.exists(p_cp) else None
        hist, hist_src = steady_history(outdir, steady_hdr)
        files = []
        for path in [] if steady_only else glob.glob(os.path.join(outdir, "lfd_cp_*.csv")):
            mt = CP_RE.match(os.path.basename(path))
            kval = None
            if mt:
                try:
                    kval = float(mt.group(2))
                except ValueError:
                    pass
            if kval is None:
                print("note: %s does not match lfd_cp_<mode>_k<k>.csv, ignored" % os.path.basename(path))
                continue
            files.append((mt.group(1), kval, mt.group(2), read_lfd_cp(path)))
        files.sort(key=lambda t: (t[0], t[1]))
    except InputError as e:
        fail(str(e), 3)
    except OSError as e:
        fail("cannot read input: %s" % e, 2)

    matplotlib, plt = _import_matplotlib()
    plt.rcParams.update({"font.size": 10, "axes.titlesize": 10, "legend.handlelength": 2.5, "figure.dpi": DPI})
    P = Plotter(outdir, args.title, plt, matplotlib)
    cond = conditions(lfd_hdr, steady_hdr)
    jobs = []  # (estimated seconds, drawing function): drawn by run_jobs, in parallel
    if steady_only:
        if steady_cp is not None:
            plot_cp_steady(P, steady_cp, cond, steady_hdr)
        drawn.extend(P.written)
        return 0

    # 1. loads per mode
    modes = []
    if lfd_hdr and isinstance(lfd_hdr.get("modes"), list):
        modes = [str(m) for m in lfd_hdr["modes"]]
    for e in lfd + pseudo + unsteady:
        if e["mode"] not in modes and mode_stem(e["mode"]) not in [mode_stem(m) for m in modes]:
            modes.append(e["mode"])
    if not modes:
        P.skip("loads_<mode>.png", "no lfd.json, pseudo_time.json or unsteady*.json results")
    for m in modes:
        has = [e for e in lfd + pseudo + unsteady if mode_stem(e["mode"]) == mode_stem(m)]
        if not has:
            P.skip("loads_%s.png" % mode_stem(m), "no results for mode %s" % m)
            continue
        jobs.append((0.3, lambda m=m: plot_loads(P, m, lfd_hdr, lfd, pseudo, unsteady, refs, cond)))
    for r in refs:
        if mode_stem(r["mode"]) not in [mode_stem(m) for m in modes]:
            print("note: reference '%s' is for mode %s, which has no results here" % (r["label"], r["mode"]))
    if not unsteady:
        print("note: no unsteady*.json (time-domain reference) in %s" % outdir)
    if not pseudo:
        print("note: no pseudo_time.json in %s" % outdir)

    # 2. steady cp
    if part == "rest":
        P.written = list(drawn)
    elif steady_cp is not None:
        jobs.append((0.1, lambda: plot_cp_steady(P, steady_cp, cond, steady_hdr)))
    else:
        P.skip("cp_steady.png", "no steady_cp.csv")

    # 3. harmonic cp, one figure per file (one reused figure per mode), plus an overlay per mode
    known = {(mode_stem(e["mode"]), k_tag(e["k_red"])) for e in lfd}
    if not lfd:
        known = {(stem, ktxt) for stem, _, ktxt, _ in files}
    units = {mode_stem(m): unit_of(m) for m in modes}
    if not files:
        P.skip("cp_<mode>_k<k>.png", "no lfd_cp_*.csv")
    per_mode = {}
    for stem, kval, ktxt, d in files:
        per_mode.setdefault(stem, []).append((stem, kval, ktxt, d))
    for stem, items in per_mode.items():
        # in chunks of at most 4 files, each on its own reused figure, so that the workers get even shares
        chunks = -(-len(items) // 4)
        for c in range(chunks):
            part = items[c::chunks]
            jobs.append((0.04 + 0.065 * len(part), lambda part=part: plot_cp_harmonics(P, part, known, cond, units)))
        if len(items) > 1:
            ov = [(kval, d) for _, kval, _, d in items]
            jobs.append((0.3, lambda stem=stem, ov=ov: plot_cp_overview(P, stem, ov, cond,
                                                                        units.get(stem, unit_of(stem)))))

    # 4. convergence
    jobs.append((0.4, lambda: plot_convergence(P, hist, hist_src, steady_hdr, lfd, pseudo, cond)))

    # 5. a wing: planform c_p contours and the station c_p (scripts/plot_wing.py)
    if glob.glob(os.path.join(outdir, "steady_surface_cp.csv")) or glob.glob(os.path.join(outdir, "*_sections*.csv")):
        import plot_wing

        def wing():
            try:
                plot_wing.plot_wing(P, outdir)
            except (InputError, plot_wing.pr.InputError) as e:  # the module, also when this file runs as __main__
                fail(str(e), 3)
        jobs.append((1.0, wing))

    run_jobs(P, jobs, plot_workers())
    P.report()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
