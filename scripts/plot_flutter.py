#!/usr/bin/env python3
"""Figures of `sdeu flutter` from OUTDIR/flutter.json alone:

  flutter_vg_mach<M>.png   damping g and frequency w/w_alpha of every branch
                           against the speed index V = U/(b w_alpha sqrt(mu))
                           (the V-g and V-f diagrams; Bisplinghoff et al. 1955,
                           Sec. 9-6), the flutter point marked
  flutter_boundary.png     V_f and w_f/w_alpha against Mach (the flutter
                           boundary; the transonic dip of Isogai 1979/1981)

usage: plot_flutter.py OUTDIR
"""
import json
import os
import sys

PROG = "plot_flutter.py"


def matplotlib_pyplot():
    """pyplot on the Agg backend; Debian's /usr/bin/python3 when this one lacks it."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return plt
    except ImportError:
        if os.path.exists("/usr/bin/python3") and not os.environ.get("SDEU_FLUTTER_REEXEC"):
            os.environ["SDEU_FLUTTER_REEXEC"] = "1"
            os.execv("/usr/bin/python3", ["/usr/bin/python3", os.path.abspath(__file__)] + sys.argv[1:])
        sys.stderr.write("%s: error: matplotlib is missing\n" % PROG)
        sys.exit(2)


def mach_tag(m):
    return ("%.4g" % m)


def vg_figure(plt, outdir, case, entry):
    fig, (ax_g, ax_w) = plt.subplots(2, 1, figsize=(6.5, 7), sharex=True)
    for b, br in enumerate(entry["branches"]):
        if not br["speed_index"]:
            continue
        ax_g.plot(br["speed_index"], br["damping"], label="branch %d" % b)
        ax_w.plot(br["speed_index"], br["frequency_ratio"], label="branch %d" % b)
    for f in entry["flutter"][:1]:
        ax_g.plot([f["speed_index"]], [0.0], "ko")
        ax_w.plot([f["speed_index"]], [f["frequency_ratio"]], "ko", label="flutter V = %.4f" % f["speed_index"])
    if entry.get("divergence_speed_index"):
        for ax in (ax_g, ax_w):
            ax.axvline(entry["divergence_speed_index"], color="r", ls=":", lw=1)
    ax_g.axhline(0.0, color="k", lw=0.5)
    ax_g.set_ylim(-1.0, 0.5)
    ax_g.set_ylabel("damping g")
    ax_w.set_ylabel(r"$\omega/\omega_\alpha$")
    ax_w.set_xlabel(r"speed index $V = U/(b\omega_\alpha\sqrt{\mu})$")
    ax_g.set_title("%s, Mach %s" % (case, mach_tag(entry["mach"])))
    ax_w.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "flutter_vg_mach%s.png" % mach_tag(entry["mach"])), dpi=110)
    plt.close(fig)


def boundary_figure(plt, outdir, data):
    pts = sorted(data["points"], key=lambda p: p["mach"])
    if not pts:
        return
    fig, (ax_v, ax_w) = plt.subplots(2, 1, figsize=(6.5, 6), sharex=True)
    ax_v.plot([p["mach"] for p in pts], [p["speed_index"] for p in pts], "o-")
    ax_w.plot([p["mach"] for p in pts], [p["frequency_ratio"] for p in pts], "s-")
    failed = [m["mach"] for m in data["machs"] if m["status"] != "ok"]
    for m in failed:
        ax_v.axvline(m, color="r", ls=":", lw=1)
    ax_v.set_ylabel(r"$V_f = U_f/(b\omega_\alpha\sqrt{\mu})$")
    ax_w.set_ylabel(r"$\omega_f/\omega_\alpha$")
    ax_w.set_xlabel("Mach")
    ax_v.set_title("%s: flutter boundary (%s)%s" % (data["case"], data["method"],
                                                   ", dotted: failed Mach" if failed else ""))
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "flutter_boundary.png"), dpi=110)
    plt.close(fig)


def main(argv):
    if len(argv) != 1:
        sys.stderr.write(__doc__)
        return 2
    outdir = argv[0]
    try:
        with open(os.path.join(outdir, "flutter.json")) as f:
            data = json.load(f)
    except (OSError, ValueError) as e:
        sys.stderr.write("%s: error: %s\n" % (PROG, e))
        return 1
    plt = matplotlib_pyplot()
    for entry in data["machs"]:
        if entry["status"] == "ok":
            vg_figure(plt, outdir, data["case"], entry)
    boundary_figure(plt, outdir, data)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
