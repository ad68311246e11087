#!/usr/bin/env python3
"""One-page text summary of an sdeu run.

Usage:
    python3 scripts/summary.py OUTPUT_DIR

Reads the solver's files in OUTPUT_DIR (steady.json or steady.unconverged.json,
lfd.json, and when present unsteady*.json and pseudo_time.json), prints a summary
(conditions, grid, steady convergence and loads, the table
k_red | mode | Re CL | Im CL | Re CM | Im CM | its | seconds, the generalized
aerodynamic force matrix per k_red, comparisons with the time-domain and
pseudo-time baselines, timings) and writes it as OUTPUT_DIR/summary.txt and, as
data, OUTPUT_DIR/summary.json (both written atomically).

Exit status: 0 when the steady solution is converged; 1 when steady.json is
missing or the newest steady run did not converge (the summary is printed and
written anyway, marked NOT CONVERGED); 2 on usage errors or when OUTPUT_DIR has
no result at all; 3 when a JSON file is malformed.
Only the Python standard library is used.
"""

import glob
import json
import math
import os
import sys
import tempfile
import textwrap

PROG = "summary.py"


class InputError(Exception):
    pass


def fail(msg, code):
    sys.stderr.write("%s: error: %s\n" % (PROG, msg))
    sys.exit(code)


def load_json(path):
    try:
        with open(path, "r", encoding="utf-8") as f:
            d = json.load(f)
    except json.JSONDecodeError as e:
        raise InputError("malformed JSON in %s: %s" % (path, e))
    except UnicodeDecodeError as e:
        raise InputError("%s is not UTF-8 text: %s" % (path, e))
    if not isinstance(d, dict):
        raise InputError("%s: top level should be an object" % path)
    return d


def num(v, path, what, required=False):
    if v is None:
        if required:
            raise InputError("%s: missing %s" % (path, what))
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise InputError("%s: %s should be a number, got %r" % (path, what, v))
    return float(v)


def pair(v, path, what, required=True):
    """[re, im] (null parts, the solver's non-finite values, stay None)."""
    if v is None and not required:
        return None
    if not isinstance(v, list) or len(v) != 2:
        raise InputError("%s: %s should be [re, im], got %r" % (path, what, v))
    return [num(v[0], path, what + "[0]"), num(v[1], path, what + "[1]")]


def first_harmonic(v, path, what):
    if isinstance(v, list) and v and isinstance(v[0], list):
        v = v[0]
    return pair(v, path, what)


def need(d, key, path, where=""):
    if key not in d:
        raise InputError("%s: missing key '%s'%s" % (path, key, where))
    return d[key]


def mode_stem(name):
    return str(name).split(":", 1)[0]


# ----------------------------------------------------------------------------
# reading

def read_steady(outdir):
    """The newest steady result: steady.json, or steady.unconverged.json when that
    is newer (the solver leaves the earlier steady.json in place when a run fails)."""
    p_ok = os.path.join(outdir, "steady.json")
    p_bad = os.path.join(outdir, "steady.unconverged.json")
    have_ok, have_bad = os.path.exists(p_ok), os.path.exists(p_bad)
    if not have_ok and not have_bad:
        return None, None, False
    use_bad = have_bad and (not have_ok or os.path.getmtime(p_bad) > os.path.getmtime(p_ok))
    path = p_bad if use_bad else p_ok
    d = load_json(path)
    s = {"file": os.path.basename(path)}
    conv = d.get("converged")
    if conv is not None and not isinstance(conv, bool):
        raise InputError("%s: 'converged' should be true or false" % path)
    s["converged"] = bool(conv) and not use_bad
    for key in ("case", "reason", "linear_solver"):
        if key in d:
            s[key] = str(d[key])
    for key in ("mach", "alpha_deg", "moment_axis", "CL", "CD", "CM", "nonlinear_iterations", "linear_iterations",
                "residual_initial", "residual_final", "residual_ratio", "cells", "unknowns", "wall_seconds"):
        if key in d:
            s[key] = num(d[key], path, key)
    for key in ("nonlinear_iterations", "linear_iterations", "cells", "unknowns"):
        if s.get(key) is not None:
            s[key] = int(s[key])
    if isinstance(d.get("seconds"), dict):
        s["seconds"] = {k: num(v, path, "seconds." + k) for k, v in d["seconds"].items()}
    hist = d.get("history")
    if hist is not None:
        if not isinstance(hist, list):
            raise InputError("%s: 'history' should be a list" % path)
        s["history_length"] = len(hist)
        for n, h in enumerate(hist):
            if not isinstance(h, dict) or "residual" not in h:
                raise InputError("%s: history[%d] should be an object with 'residual'" % (path, n))
            num(h["residual"], path, "history[%d].residual" % n)
    return s, path, use_bad and have_ok


def read_results(path):
    d = load_json(path)
    res = need(d, "results", path)
    if not isinstance(res, list):
        raise InputError("%s: 'results' should be a list" % path)
    out = []
    for n, r in enumerate(res):
        where = " in results[%d]" % n
        if not isinstance(r, dict):
            raise InputError("%s: results[%d] should be an object" % (path, n))
        e = {"mode": str(need(r, "mode", path, where)),
             "k_red": num(need(r, "k_red", path, where), path, "results[%d].k_red" % n, required=True),
             "CL": pair(need(r, "CL", path, where), path, "results[%d].CL" % n),
             "CM": pair(need(r, "CM", path, where), path, "results[%d].CM" % n)}
        if "CD" in r:
            e["CD"] = pair(r["CD"], path, "results[%d].CD" % n, required=False)
        for key in ("linear_iterations", "true_residual", "wall_seconds"):
            if key in r:
                e[key] = num(r[key], path, "results[%d].%s" % (n, key))
        if e.get("linear_iterations") is not None:
            e["linear_iterations"] = int(e["linear_iterations"])
        if "preconditioner_built" in r:
            e["preconditioner_built"] = bool(r["preconditioner_built"])
        if "generalized_force" in r:
            gf = r["generalized_force"]
            if not isinstance(gf, list):
                raise InputError("%s: results[%d].generalized_force should be a list" % (path, n))
            e["generalized_force"] = [pair(z, path, "results[%d].generalized_force[%d]" % (n, i))
                                      for i, z in enumerate(gf)]
        out.append(e)
    hdr = {}
    for key in ("case", "k_red_definition", "conventions", "deformation", "limiter", "solver"):
        if key in d:
            hdr[key] = str(d[key])
    for key in ("mach", "alpha_deg", "pitch_axis", "moment_axis", "cells", "seconds_jacobian_assembly",
                "seconds_motion_source", "wall_seconds"):
        if key in d:
            hdr[key] = num(d[key], path, key)
    if hdr.get("cells") is not None:
        hdr["cells"] = int(hdr["cells"])
    modes = d.get("modes")
    if modes is not None:
        if not isinstance(modes, list):
            raise InputError("%s: 'modes' should be a list" % path)
        hdr["modes"] = [str(m) for m in modes]
    else:
        hdr["modes"] = []
    for e in out:
        if e["mode"] not in hdr["modes"]:
            hdr["modes"].append(e["mode"])
    return hdr, out


def read_unsteady(path):
    d = load_json(path)
    e = {"file": os.path.basename(path),
         "mode": str(need(d, "mode", path)),
         "k_red": num(need(d, "k_red", path), path, "k_red", required=True),
         "CL": first_harmonic(need(d, "CL", path), path, "CL"),
         "CM": first_harmonic(d["CM"], path, "CM") if "CM" in d else None}
    for key in ("amplitude", "CL_mean", "periods", "steps_per_period", "periodicity_error", "wall_seconds"):
        if key in d:
            e[key] = num(d[key], path, key)
    if "amplitude_units" in d:
        e["amplitude_units"] = str(d["amplitude_units"])
    if d.get("per_unit_amplitude", True) is False:
        a = e.get("amplitude")
        if a is None or a == 0:
            raise InputError("%s: per_unit_amplitude is false but the amplitude is missing or zero" % path)
        if mode_stem(e["mode"]) in ("pitch", "flap") and e.get("amplitude_units", "deg") == "deg":
            a = math.radians(a)
        for key in ("CL", "CM"):
            if e[key] is not None:
                e[key] = [None if v is None else v / a for v in e[key]]
    return e


# ----------------------------------------------------------------------------
# formatting

def f(v, fmt="%.6g"):
    return "n/a" if v is None else ("nan" if isinstance(v, float) and math.isnan(v) else fmt % v)


def fx(v, width=10, prec=5):
    """Fixed-point in a column; scientific when too large or too small to read."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return ("nan" if v is not None else "n/a").rjust(width)
    if v != 0 and (abs(v) >= 10 ** (width - prec - 3) or abs(v) < 10 ** (-prec)):
        return ("%.*e" % (max(prec - 3, 1), v)).rjust(width)
    return ("%.*f" % (prec, v)).rjust(width)


def cz(z):
    if z is None:
        return "n/a".rjust(21)
    re_, im_ = z
    if re_ is None or im_ is None:
        return "nan".rjust(21)
    return "%+.4e%+.4ei" % (re_, im_)


def table(header, rows, align=None):
    w = [len(h) for h in header]
    for r in rows:
        w = [max(a, len(c)) for a, c in zip(w, r)]
    align = align or ["r"] * len(header)
    line = lambda cells: " | ".join(c.ljust(n) if a == "l" else c.rjust(n) for c, n, a in zip(cells, w, align))
    out = [line(header), "-+-".join("-" * n for n in w)]
    out += [line(r) for r in rows]
    return out


def k_key(k):
    return "%.4g" % k


# ----------------------------------------------------------------------------

def read_sections(steady_path, lfd_path):
    """Wing sections (3D runs): the steady ones of steady.json and the lfd first
    harmonics per result of lfd.json, or None."""
    out = {"steady": [], "lfd": []}
    if steady_path and os.path.exists(steady_path):
        for n, sec in enumerate(load_json(steady_path).get("sections") or []):
            w = "sections[%d]." % n
            out["steady"].append({k: num(sec.get(k), steady_path, w + k) for k in
                                  ("eta", "y", "chord", "x_le", "twist_deg", "cl", "cd", "cm")})
    if lfd_path and os.path.exists(lfd_path):
        for n, r in enumerate(load_json(lfd_path).get("results") or []):
            for m, sec in enumerate(r.get("sections") or []):
                w = "results[%d].sections[%d]." % (n, m)
                out["lfd"].append({"mode": str(r.get("mode")), "k_red": num(r.get("k_red"), lfd_path, "k_red"),
                                   "eta": num(sec.get("eta"), lfd_path, w + "eta"),
                                   "cl": pair(sec.get("cl"), lfd_path, w + "cl"),
                                   "cm": pair(sec.get("cm"), lfd_path, w + "cm")})
    return out if out["steady"] or out["lfd"] else None


def render_sections(ws):
    """Lines of the wing-section block of summary.txt."""
    L = ["", "WING SECTIONS  per unit span and local chord; cm nose-up about x/c = moment_axis of the local chord",
         "            line (steady_sections.csv, lfd_sections_<mode>_k<k>.csv: c_p along them)"]
    if ws["steady"]:
        rows = [[f(e["eta"], "%.4g"), f(e["y"], "%.5g"), f(e["chord"], "%.5g"), f(e["x_le"], "%.5g"),
                 f(e["twist_deg"], "%.3f"), f(e["cl"], "%.5f"), f(e["cd"], "%.5f"), f(e["cm"], "%.5f")]
                for e in ws["steady"]]
        L += ["  " + l for l in table(["y/s", "y", "chord", "x_le", "twist deg", "cl", "cd", "cm"], rows,
                                      ["r"] * 8)]
    if ws["lfd"]:
        rows = [[f(e["k_red"], "%.4g"), e["mode"], f(e["eta"], "%.4g"), fx(e["cl"][0]), fx(e["cl"][1]),
                 fx(e["cm"][0]), fx(e["cm"][1])]
                for e in sorted(ws["lfd"], key=lambda e: (e["k_red"], e["mode"], e["eta"]))]
        L += ["  " + l for l in table(["k_red", "mode", "y/s", "Re cl", "Im cl", "Re cm", "Im cm"], rows,
                                      ["r", "l", "r", "r", "r", "r", "r"])]
    return L


def build(outdir):
    """Read everything -> (summary dict, exit code)."""
    steady, steady_path, stale_ok = read_steady(outdir)
    p_lfd = os.path.join(outdir, "lfd.json")
    lfd_hdr, lfd = (read_results(p_lfd) if os.path.exists(p_lfd) else (None, []))
    p_ps = os.path.join(outdir, "pseudo_time.json")
    ps_hdr, pseudo = (read_results(p_ps) if os.path.exists(p_ps) else (None, []))
    unsteady = []
    for p in sorted(glob.glob(os.path.join(outdir, "unsteady*.json"))):
        e = read_unsteady(p)
        dup = [u for u in unsteady if u["mode"] == e["mode"] and u["k_red"] == e["k_red"]
               and u["CL"] == e["CL"] and u["CM"] == e["CM"]]
        if dup:
            dup[0]["file"] += ", " + e["file"]
        else:
            unsteady.append(e)
    if steady is None and lfd_hdr is None and not unsteady and ps_hdr is None:
        fail("%s has no sdeu results (no steady.json, steady.unconverged.json or lfd.json)" % outdir, 2)

    warnings = []
    if steady is None:
        status = "NOT CONVERGED: steady.json is missing"
    elif not steady["converged"]:
        status = "NOT CONVERGED: %s says the steady solve did not converge%s%s" % (
            steady["file"], (" (%s)" % steady["reason"]) if steady.get("reason") else "",
            " (newest run in steady.unconverged.json; steady.json is from an earlier run)" if stale_ok else "")
    else:
        status = "converged"
    converged = steady is not None and steady["converged"]

    src = [d for d in (lfd_hdr, steady, ps_hdr) if d]
    pick = lambda key: next((d[key] for d in src if d.get(key) is not None), None)
    cond = {"case": pick("case"), "mach": pick("mach"), "alpha_deg": pick("alpha_deg")}
    if lfd_hdr:
        for key in ("pitch_axis", "moment_axis", "k_red_definition", "conventions"):
            if lfd_hdr.get(key) is not None:
                cond[key if key != "moment_axis" else "moment_axis_lfd"] = lfd_hdr[key]
    if steady and steady.get("moment_axis") is not None:
        cond["moment_axis_steady"] = steady["moment_axis"]
    for key in ("mach", "alpha_deg"):
        vals = {round(d[key], 12) for d in src if d.get(key) is not None}
        if len(vals) > 1:
            warnings.append("%s differs between the files: %s" % (key, sorted(vals)))
    grid = {"cells": pick("cells"), "unknowns": steady.get("unknowns") if steady else None}
    if steady and lfd_hdr and steady.get("cells") and lfd_hdr.get("cells") and steady["cells"] != lfd_hdr["cells"]:
        warnings.append("steady (%d cells) and lfd (%d cells) were run on different grids"
                        % (steady["cells"], lfd_hdr["cells"]))
    if steady and lfd_hdr and os.path.exists(p_lfd) and steady_path \
            and os.path.getmtime(steady_path) > os.path.getmtime(p_lfd) + 1.0:
        warnings.append("%s is newer than lfd.json: lfd.json may be linearized about an earlier steady state"
                        % os.path.basename(steady_path))

    modes = list(lfd_hdr["modes"]) if lfd_hdr else []
    order = {m: i for i, m in enumerate(modes)}
    rows = sorted(lfd, key=lambda e: (e["k_red"], order.get(e["mode"], len(order)), e["mode"]))

    # generalized aerodynamic forces: Q[i][j] = generalized force in mode i due to unit motion in mode j,
    # the lfd solve of mode j holds column j
    gaf = []
    if any("generalized_force" in e for e in lfd):
        ks = sorted({e["k_red"] for e in lfd})
        for k in ks:
            cols = {e["mode"]: e.get("generalized_force") for e in lfd if e["k_red"] == k}
            n = max((len(c) for c in cols.values() if c), default=0)
            Q = []
            for i in range(n):
                Q.append([cols[m][i] if cols.get(m) and i < len(cols[m]) else None for m in modes])
            gaf.append({"k_red": k, "rows": modes[:n] if n == len(modes) else ["mode %d" % i for i in range(n)],
                        "columns": modes, "Q": Q})

    lfd_by = {(mode_stem(e["mode"]), k_key(e["k_red"])): e for e in lfd}

    def compare(points):
        out = []
        for p in sorted(points, key=lambda e: (e["k_red"], order.get(e["mode"], len(order)), e["mode"])):
            q = lfd_by.get((mode_stem(p["mode"]), k_key(p["k_red"])))
            c = dict(p)
            if q:
                for key in ("CL", "CM"):
                    a, b = p.get(key), q.get(key)
                    if a and b and None not in a and None not in b:
                        c["d" + key + "_vs_lfd"] = math.hypot(a[0] - b[0], a[1] - b[1])
            out.append(c)
        return out

    timings = {}
    if steady:
        timings["steady_wall_seconds"] = steady.get("wall_seconds")
        for k, v in (steady.get("seconds") or {}).items():
            timings["steady_" + k + "_seconds"] = v
    if lfd_hdr:
        timings["lfd_wall_seconds"] = lfd_hdr.get("wall_seconds")
        timings["lfd_jacobian_assembly_seconds"] = lfd_hdr.get("seconds_jacobian_assembly")
        timings["lfd_motion_source_seconds"] = lfd_hdr.get("seconds_motion_source")
        solves = [e.get("wall_seconds") for e in lfd if e.get("wall_seconds") is not None]
        timings["lfd_solves_seconds"] = sum(solves) if solves else None
        timings["lfd_solves"] = len(lfd)
        if solves:
            timings["lfd_seconds_per_solve"] = sum(solves) / len(solves)
    un_t = [u.get("wall_seconds") for u in unsteady if u.get("wall_seconds") is not None]
    if un_t:
        timings["unsteady_wall_seconds"] = sum(un_t)
    timings = {k: v for k, v in timings.items() if v is not None}

    summary = {
        "output_dir": os.path.abspath(outdir),
        "status": status,
        "converged": converged,
        "conditions": {k: v for k, v in cond.items() if v is not None},
        "grid": {k: v for k, v in grid.items() if v is not None},
        "steady": steady,
        "lfd": None if lfd_hdr is None else {
            "modes": modes,
            "solver": lfd_hdr.get("solver"), "deformation": lfd_hdr.get("deformation"),
            "limiter": lfd_hdr.get("limiter"),
            "results": rows,
            "max_true_residual": max((e["true_residual"] for e in lfd if e.get("true_residual") is not None),
                                     default=None),
            "generalized_aerodynamic_forces": gaf,
        },
        "unsteady": compare(unsteady) if unsteady else None,
        "pseudo_time": compare(pseudo) if ps_hdr is not None else None,
        "wing_sections": read_sections(steady_path, p_lfd),
        "timings": timings,
        "warnings": warnings,
    }
    return summary, (0 if converged else 1)


def render(s):
    L = []
    bar = "=" * 78
    L.append(bar)
    c = s["conditions"]
    title = "sdeu run summary"
    if c.get("case"):
        title += ": " + c["case"]
    L.append(title)
    L.append("output   %s" % s["output_dir"])
    L.append("status   %s" % ("converged" if s["converged"] else "*** " + s["status"] + " ***"))
    L.append(bar)
    cl = "Mach %s   alpha %s deg" % (f(c.get("mach"), "%.6g"), f(c.get("alpha_deg"), "%.6g"))
    if c.get("pitch_axis") is not None:
        cl += "   pitch axis x/c %s" % f(c["pitch_axis"], "%.4g")
    L.append("conditions  " + cl)
    ax = []
    if c.get("moment_axis_steady") is not None:
        ax.append("steady CM about x/c %s" % f(c["moment_axis_steady"], "%.4g"))
    if c.get("moment_axis_lfd") is not None:
        ax.append("lfd CM about x/c %s" % f(c["moment_axis_lfd"], "%.4g"))
    if ax:
        L.append("            " + ", ".join(ax))
    if c.get("k_red_definition"):
        L.append("            k_red = %s" % c["k_red_definition"])
    g = s["grid"]
    L.append("grid        %s cells%s" % (f(g.get("cells"), "%d"),
                                         (", %d unknowns" % g["unknowns"]) if g.get("unknowns") else ""))
    L.append("")
    st = s["steady"]
    if st is None:
        L.append("STEADY      steady.json missing: NOT CONVERGED / not run")
    else:
        L.append("STEADY      (%s) %s%s" % (st["file"], "converged" if st["converged"] else "NOT CONVERGED",
                                            (" - " + st["reason"]) if st.get("reason") else ""))
        L.append("            %s Newton iterations, %s linear iterations, |R|/|R0| = %s (|R0| %s -> %s)"
                 % (f(st.get("nonlinear_iterations"), "%d"), f(st.get("linear_iterations"), "%d"),
                    f(st.get("residual_ratio"), "%.3e"), f(st.get("residual_initial"), "%.3e"),
                    f(st.get("residual_final"), "%.3e")))
        L.append("            CL %s   CD %s   CM %s" % (f(st.get("CL"), "%.6g"), f(st.get("CD"), "%.6g"),
                                                       f(st.get("CM"), "%.6g")))
        if st.get("linear_solver"):
            L.append("            linear solver %s" % st["linear_solver"])
    L.append("")
    lf = s["lfd"]
    if lf is None:
        L.append("LFD         lfd.json missing: no frequency-domain results")
    else:
        L.append("LFD         modes %s; %s; deformation %s; limiter %s"
                 % (", ".join(lf["modes"]) or "-", lf.get("solver") or "?", lf.get("deformation") or "?",
                    lf.get("limiter") or "?"))
        if c.get("conventions"):
            L += textwrap.wrap("(" + c["conventions"] + ")", 78, initial_indent=" " * 12,
                               subsequent_indent=" " * 13, break_on_hyphens=False)
        rows = []
        for e in lf["results"]:
            rows.append([f(e["k_red"], "%.4g"), e["mode"], fx(e["CL"][0]), fx(e["CL"][1]), fx(e["CM"][0]),
                         fx(e["CM"][1]), f(e.get("linear_iterations"), "%d"), f(e.get("wall_seconds"), "%.3f")])
        L += ["  " + l for l in table(["k_red", "mode", "Re CL", "Im CL", "Re CM", "Im CM", "its", "seconds"],
                                      rows, ["r", "l", "r", "r", "r", "r", "r", "r"])]
        if lf.get("max_true_residual") is not None:
            L.append("  largest true linear residual %.2e" % lf["max_true_residual"])
        if lf["generalized_aerodynamic_forces"]:
            L.append("")
            L.append("  generalized aerodynamic forces Q_ij(k): force in mode i (row) due to unit motion j (column),")
            L.append("  gauge loads per q_inf A, A = c (2D) or span x chord (3D) (definition in lfd_gaf.txt, README)")
            for blk in lf["generalized_aerodynamic_forces"]:
                hdr = ["k = %s" % f(blk["k_red"], "%.4g")] + ["j = " + m for m in blk["columns"]]
                rows = [["i = " + r] + [cz(z) for z in q] for r, q in zip(blk["rows"], blk["Q"])]
                L += ["  " + l for l in table(hdr, rows, ["l"] + ["r"] * len(blk["columns"]))]
    for key, name in (("unsteady", "TIME DOMAIN (nonlinear, unsteady*.json)"),
                      ("pseudo_time", "PSEUDO TIME (pseudo_time.json)")):
        pts = s.get(key)
        if pts is None:
            continue
        L.append("")
        L.append(name)
        rows = []
        for e in pts:
            CM = e.get("CM") or [None, None]
            extra = f(e.get("periodicity_error"), "%.1e") if key == "unsteady" else f(e.get("linear_iterations"), "%d")
            rows.append([f(e["k_red"], "%.4g"), e["mode"], fx(e["CL"][0]), fx(e["CL"][1]), fx(CM[0]), fx(CM[1]),
                         f(e.get("dCL_vs_lfd"), "%.2e"), f(e.get("dCM_vs_lfd"), "%.2e"), extra])
        L += ["  " + l for l in table(["k_red", "mode", "Re CL", "Im CL", "Re CM", "Im CM", "|dCL| lfd",
                                       "|dCM| lfd", "period err" if key == "unsteady" else "its"],
                                      rows, ["r", "l"] + ["r"] * 7)]
    if s.get("wing_sections"):
        L += render_sections(s["wing_sections"])
    L.append("")
    t = s["timings"]
    if t:
        L.append("TIMINGS (s)")
        parts = []
        if "steady_wall_seconds" in t:
            sub = ", ".join("%s %.3f" % (k[len("steady_"):-len("_seconds")], v) for k, v in t.items()
                            if k.startswith("steady_") and k != "steady_wall_seconds")
            parts.append("steady %.3f%s" % (t["steady_wall_seconds"], (" (" + sub + ")") if sub else ""))
        if "lfd_wall_seconds" in t or "lfd_solves_seconds" in t:
            sub = []
            if "lfd_jacobian_assembly_seconds" in t:
                sub.append("Jacobian %.3f" % t["lfd_jacobian_assembly_seconds"])
            if "lfd_motion_source_seconds" in t:
                sub.append("motion sources %.3f" % t["lfd_motion_source_seconds"])
            if "lfd_solves_seconds" in t:
                sub.append("%d solve(s) %.3f, %.3f each" % (t["lfd_solves"], t["lfd_solves_seconds"],
                                                          t.get("lfd_seconds_per_solve", float("nan"))))
            parts.append("lfd %s (%s)" % (f(t.get("lfd_wall_seconds"), "%.3f"), ", ".join(sub)))
        if "unsteady_wall_seconds" in t:
            parts.append("time domain %.3f" % t["unsteady_wall_seconds"])
        L += ["  " + p for p in parts]
    for w in s["warnings"]:
        L.append("WARNING: " + w)
    L.append(bar)
    return "\n".join(L) + "\n"


def write_atomically(path, text):
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=d)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def main(argv):
    if len(argv) != 1 or argv[0] in ("-h", "--help"):
        sys.stderr.write("usage: python3 scripts/summary.py OUTPUT_DIR\n")
        return 0 if argv and argv[0] in ("-h", "--help") else 2
    outdir = argv[0]
    if not os.path.isdir(outdir):
        fail("%s is not a directory" % outdir, 2)
    try:
        summary, code = build(outdir)
    except InputError as e:
        fail(str(e), 3)
    except OSError as e:
        fail("cannot read input: %s" % e, 2)
    text = render(summary)
    sys.stdout.write(text)
    try:
        write_atomically(os.path.join(outdir, "summary.txt"), text)
        write_atomically(os.path.join(outdir, "summary.json"),
                         json.dumps(summary, indent=2, allow_nan=False, default=str) + "\n")
    except (OSError, ValueError) as e:
        fail("cannot write the summary into %s: %s" % (outdir, e), 2)
    if code:
        sys.stderr.write("%s: error: %s (summary written to %s)\n"
                         % (PROG, summary["status"], os.path.join(outdir, "summary.txt")))
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
