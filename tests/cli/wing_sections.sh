#!/usr/bin/env bash
# Wing sections through the programs (src/cli/wing_sections.hpp): the 2D
# NACA 0012 case (Mach 0.6, α 1.5°, coarse C-grid) against the same case on
# its one-layer 3D extrusion (-grid_extrude: the 2D problem on the 3D path),
# stations y/s = 0.5 (between the k-planes) and 1 (on one).
#  * steady: the section c_p at every cut segment is the 2D face c_p, and the
#    section c_l, c_d, c_m (per local chord, moment about the local chord line
#    at x/c = moment_axis) are the 2D C_L, C_D, C_M about the same point, per
#    the same chord;
#  * lfd (pitch and plunge, k 0.2): the section first harmonics c̃_l, c̃_m are
#    the 2D C̃_L, C̃_M, and the section c_p harmonics the 2D ones;
#  * unsteady (a short march): the section rows hold the time-domain face c_p.
# The two runs are separate nonlinear and linear solves (steady to the round-
# off floor, lfd to -lfd_rtol 1e-10), so they agree to the solver tolerance:
# asserted 1e-10 of the lift (steady) and 1e-9 (lfd), c_p 1e-10 (the CSVs'
# 12 digits); measured 1e-12 and 7e-13. With the limiter's default K the two
# paths differ by 8e-4 in c_L, with the blended deformation by 4e-5 in the
# pitch c̃_L (see GRID, LFD): discretization differences, not the sections'.
# Also: the planform and section files and the figures of scripts/plot_wing.py
# exist, the LANN wing's sections (below), and bad stations are refused
# naming the value.
set -euo pipefail
source "$(dirname "$0")/lib.bash"
# -ref_chord 1: the 2D convention (a 3D grid's default c_ref is the wall's x-extent on the root
# plane, 1.0089 for this closed NACA 0012; it sets k_red = omega c_ref / U and the limiter's scale)
GRID="-grid_airfoil naca0012 -grid_ni 100 -grid_ni_wake 14 -grid_nj 16 -grid_farfield 15 -quiet -mach 0.6 -alpha 1.5
  -ref_chord 1"
# -lfd_deformation rigid: the blended grid perturbation weighs the wall nodes by 3D distances on
# the 3D path, a different (equally valid) interior motion, which moves the pitch loads by 4e-5
LFD="-lfd_k_red 0.2 -lfd_modes pitch,plunge -pitch_axis 0.25 -lfd_rtol 1e-10 -lfd_write_vtk 0 -lfd_deformation rigid"
expect_ok "3D steady with sections" "$SDEU" steady $GRID -grid_extrude 0.2 -wing_stations 0.5,1 -steady_write_vtk 0 \
  -output_dir d3
# the 2D moment axis: the section's reference point (the chord of the closed
# NACA 0012 is not exactly 1)
XR=$(json d3/steady.json "j['sections'][0]['x_moment_reference']")
expect_ok "2D steady" "$SDEU" steady $GRID -moment_axis "$XR" -steady_write_vtk 0 -output_dir d2
expect_ok "3D lfd" "$SDEU" lfd $GRID -grid_extrude 0.2 -wing_stations 0.5,1 $LFD -output_dir d3
expect_ok "2D lfd" "$SDEU" lfd $GRID -moment_axis "$XR" $LFD -output_dir d2
expect_ok "3D unsteady (8 steps)" "$SDEU" unsteady $GRID -grid_extrude 0.2 -wing_stations 0.5,1 -unsteady_k_red 0.2 \
  -unsteady_amplitude 0.01 -unsteady_periods 1 -unsteady_steps_per_period 8 -output_dir d3
cat > compare.py <<'PY'
import csv, json, sys
def table(path):
    rows = [l for l in open(path) if not l.startswith('#')]
    r = list(csv.DictReader(rows))
    return [{k: float(v) for k, v in x.items()} for x in r]
s3, s2 = json.load(open('d3/steady.json')), json.load(open('d2/steady.json'))
bad = 0
def close(what, a, b, tol):
    global bad
    ok = abs(a - b) <= tol
    print('%s %-34s %.12g vs %.12g (diff %.2e, tol %.1e)' % ('ok  ' if ok else 'FAIL', what, a, b, abs(a - b), tol))
    bad += not ok
assert [s['eta'] for s in s3['sections']] == [0.5, 1.0]
for s in s3['sections']:
    c = s['chord']
    close('steady cl*c eta %g' % s['eta'], s['cl'] * c, s2['CL'], 1e-10 * abs(s2['CL']))
    close('steady cd*c eta %g' % s['eta'], s['cd'] * c, s2['CD'], 1e-10 * abs(s2['CL']))
    close('steady cm*c^2 eta %g' % s['eta'], s['cm'] * c * c, s2['CM'], 1e-10 * abs(s2['CL']))
def at(faces, r, up='y'):
    """the face row whose centre is the section row's point (the 2D (x, y) is the 3D (x, z))"""
    m = min(faces, key=lambda q: (q['x'] - r['x']) ** 2 + (q[up] - r['z']) ** 2)
    assert abs(m['x'] - r['x']) + abs(m[up] - r['z']) < 1e-12, (m, r)
    return m
# section c_p against the 2D wall c_p at the same face centres
cp2 = table('d2/steady_cp.csv')
sec = table('d3/steady_sections.csv')
worst = max(abs(r['cp'] - at(cp2, r)['cp']) for r in sec)
n = len(sec)
close('steady section cp, %d points' % n, worst, 0.0, 1e-10)
assert n == 2 * len(cp2), (n, len(cp2))
# time domain: the section rows carry the face values of its c_p file
uf, us = table('d3/unsteady_pitch_k0.2_cp.csv'), table('d3/unsteady_pitch_k0.2_sections.csv')
worst = max(max(abs(r[c] - at(uf, r, 'z')[c]) for c in ('cp_mean', 'cp_re', 'cp_im')) for r in us)
close('unsteady section cp, %d points' % len(us), worst, 0.0, 0.0)
# x/c of the section rows: x over the chord from the leading edge
c0 = s3['sections'][0]
close('x_c of the last row', sec[-1]['x_c'], (sec[-1]['x'] - c0['x_le']) / c0['chord'], 1e-10)
# lfd
l3, l2 = json.load(open('d3/lfd.json')), json.load(open('d2/lfd.json'))
for r3 in l3['results']:
    r2 = [r for r in l2['results'] if r['mode'] == r3['mode'] and r['k_red'] == r3['k_red']][0]
    scale = abs(complex(*r2['CL']))
    for s in r3['sections']:
        c = [g['chord'] for g in l3['sections'] if g['eta'] == s['eta']][0]
        for part in (0, 1):
            close('%s cl%s*c eta %g' % (r3['mode'], 're im'.split()[part], s['eta']), s['cl'][part] * c,
                  r2['CL'][part], 1e-9 * scale)
            close('%s cm%s*c^2 eta %g' % (r3['mode'], 're im'.split()[part], s['eta']), s['cm'][part] * c * c,
                  r2['CM'][part], 1e-9 * scale)
    h2 = table('d2/lfd_cp_%s_k0.2.csv' % r3['mode'])
    sec = table('d3/lfd_sections_%s_k0.2.csv' % r3['mode'])
    hs = max(abs(complex(r['cp_re'], r['cp_im'])) for r in h2)
    worst = max(max(abs(r[c] - at(h2, r)[c]) for c in ('cp_re', 'cp_im')) for r in sec)
    close('%s section cp harmonic (of max %.3g)' % (r3['mode'], hs), worst, 0.0, 1e-10 * hs)
sys.exit(1 if bad else 0)
PY
expect_ok "sections equal the 2D answer" python3 compare.py
python3 compare.py | sed 's/^/     /'
for f in steady_surface_cp.csv steady_sections.csv lfd_surface_cp_pitch_k0.2.csv lfd_sections_plunge_k0.2.csv; do
  check "d3/$f written" "__import__('os').path.getsize('d3/$f') > 0"
done
check "2D writes no wing files" "not __import__('glob').glob('d2/*section*') + __import__('glob').glob('d2/*surface_cp*')"
expect_ok "wing figures" python3 "$SRC/scripts/plot_wing.py" d3
for f in wing_sections_steady.png wing_sections_pitch_k0.2.png; do
  check "d3/$f drawn" "__import__('os').path.getsize('d3/$f') > 10000"
done
# one layer has no planform: the contour plot says so; on a made-up swept,
# tapered planform (a c_p file of that layout) it is drawn
check "no planform contours of one layer" "'one span station' in __import__('subprocess').run(['python3', '$SRC/scripts/plot_wing.py', 'd3'], capture_output=True, text=True).stdout"
mkdir -p plan
python3 - <<'PY'
import math
with open('plan/steady_surface_cp.csv', 'w') as f:
    f.write('# made-up wall c_p of a swept tapered wing\nx,y,z,upper,cp\n')
    for k in range(20):
        y = (k + 0.5) / 20
        for i in range(40):
            for up in (1, 0):
                xc = (i + 0.5) / 40
                x = 0.5 * y + (1 - 0.5 * y) * xc
                cp = -0.6 * math.exp(-20 * (xc - 0.3 - 0.2 * y) ** 2) if up else 0.2 * xc
                f.write('%.9g,%.9g,0,%d,%.9g\n' % (x, y, up, cp))
PY
expect_ok "planform contours" python3 "$SRC/scripts/plot_wing.py" plan
check "plan/wing_cp_upper.png drawn" "__import__('os').path.getsize('plan/wing_cp_upper.png') > 10000"
expect_ok "summary" python3 "$SRC/scripts/summary.py" d3
check "summary.txt lists the sections (2 modes x 2 stations)" "[open('d3/summary.txt').read().split('WING SECTIONS')[1].split('TIMINGS')[0].count(' %s ' % m) for m in ('pitch', 'plunge')] == [2, 2]"
expect_ok "3D steady, -wing_stations none" "$SDEU" steady $GRID -grid_extrude 0.2 -wing_stations none -steady_write_vtk 0 \
  -output_dir none3
check "none: no sections, the wall c_p still" "'sections' not in __import__('json').load(open('none3/steady.json')) and not __import__('os').path.exists('none3/steady_sections.csv') and __import__('os').path.exists('none3/steady_surface_cp.csv')"
# the LANN wing on a coarse C-H grid (cases/lann_m082.opts): the cuts at the
# two stations of the test, which are defining sections, have that section's
# chord and leading edge (in root chords: 0.80618, 0.46902 at y/s = 0.325;
# 0.61090, 0.93807 at 0.65) and twist (1.58°, 0.42°). The grid's slices are
# elsewhere, so the cut interpolates between two neighbouring lofted slices
# (chord, leading edge to 0.2 %); the twist is read off the leading-edge node,
# within a surface cell (~0.002 c) of the true leading edge: ≤ 0.12°.
expect_ok "LANN coarse steady" "$SDEU" steady "$SRC/cases/lann_m082.opts" -grid_ni 64 -grid_ni_wake 8 -grid_nj 12 \
  -grid_nk 16 -grid_nk_wing 10 -steady_write_vtk 0 -steady_write_cgns 0 -quiet -output_dir lann
cat > lann.py <<'PY'
import json, sys
ref = {0.325: (0.80618, 0.46902, 1.58), 0.65: (0.61090, 0.93807, 0.42)}
bad = 0
for s in json.load(open('lann/steady.json'))['sections']:
    c, x, t = ref[s['eta']]
    for what, a, b, tol in (('chord', s['chord'], c, 2e-3 * c), ('x_le', s['x_le'], x, 2e-3 * c),
                            ('twist_deg', s['twist_deg'], t, 0.12)):
        ok = abs(a - b) <= tol
        bad += not ok
        print('%s y/s %g %-9s %.5f vs %.5f (tol %.4f)' % ('ok  ' if ok else 'FAIL', s['eta'], what, a, b, tol))
sys.exit(bad)
PY
expect_ok "LANN sections: chord, leading edge, twist of the defining sections" python3 lann.py
python3 lann.py | sed 's/^/     /'
expect_ok "LANN figures" python3 "$SRC/scripts/plot_wing.py" lann
check "lann/wing_cp_upper.png drawn" "__import__('os').path.getsize('lann/wing_cp_upper.png') > 10000"
expect_fail "station out of range" "wing_stations.*1.5" "$SDEU" steady $GRID -grid_extrude 0.2 -wing_stations 0.5,1.5 \
  -output_dir bad
expect_fail "stations on a 2D grid" "wing_stations.*2D" "$SDEU" steady $GRID -wing_stations 0.5 -output_dir bad
finish
