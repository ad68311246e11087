"""Compare time-domain runs (several steps per period) with the frequency domain.

usage: timedomain_check.py LFD_JSON TD_JSON_16 TD_JSON_32 ... (increasing steps per period)
Checks: the time-domain first harmonic converges as the steps double (successive changes
shrink; BDF2: about 4x), and its Richardson-extrapolated value agrees with lfd within 0.5 %
(c_L and c_M). (The error against lfd itself need not fall monotonically: what remains of the
start-up transient after 3 periods, ~0.2 % for subsonic cases, is of the same order.)
"""
import json
import sys

lfd = json.load(open(sys.argv[1]))
tds = [json.load(open(f)) for f in sys.argv[2:]]
ok = True
for key in ("CL", "CM"):
    ref = next(complex(*e[key]) for e in lfd["results"] if e["mode"] == tds[0]["mode"] and abs(e["k_red"] - tds[0]["k_red"]) < 1e-12)
    vals = [complex(*t[key]) for t in tds]
    errs = [abs(v - ref) / abs(ref) for v in vals]
    ext = vals[-1] + (vals[-1] - vals[-2]) / 3.0
    e_ext = abs(ext - ref) / abs(ref)
    print("  %s k=%g: lfd %s; time domain %s; errors %s; extrapolated %.4f %+.4fi, error %.2e" % (
        key, tds[0]["k_red"], "%.4f%+.4fi" % (ref.real, ref.imag),
        " ".join("%d:%.4f%+.4fi" % (t["steps_per_period"], v.real, v.imag) for t, v in zip(tds, vals)),
        " ".join("%.1e" % e for e in errs), ext.real, ext.imag, e_ext))
    changes = [abs(vals[i + 1] - vals[i]) for i in range(len(vals) - 1)]
    ok = ok and e_ext < 5e-3 and all(changes[i + 1] < changes[i] for i in range(len(changes) - 1))
    ok = ok and all(t["periodicity_error"] < 1e-2 for t in tds)
sys.exit(0 if ok else 1)
