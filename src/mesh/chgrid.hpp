// Single-block C-H grid around a half wing (issue 15, item 2).
//
// Units and axes: lengths in root chords (the planform divided by the root
// chord; the root leading edge at x = 0, z = 0 when the planform puts it
// there), x chordwise, y spanwise from the symmetry plane y = 0, z up.
//
// Topology: i wraps around the local section as the 2D C-grid's i does
// (cgrid.hpp) but in the opposite direction (upper wake branch, upper
// surface from the trailing edge to the leading edge, lower surface, lower
// wake branch), so that with k along +y the (i,j,k) triad is right-handed and
// every volume positive; j runs from the surface and the wake cut to the far
// field, k from the root (k = 0, y = 0) to the far field beyond the tip
// (k = nk). Node (i,j,k) of a slice k lies in the plane y = y_k.
//
// Slices: at each wing station k < nk_wing the C-slice is the 2D elliptic
// C-grid (make_c_grid) of the lofted local section (wing.hpp) in local chord
// units, scaled by the local chord and shifted to the local leading edge. All
// spacings are fractions of the local chord and the far field radius is
// farfield root chords at every station, so neighbouring slices differ as
// little as their sections do (with sweep the upstream far field of an
// outboard slice is closer to the root: the far field is at least farfield
// − (spread of the mid-chord x + half the largest chord) from the wing, which
// make_ch_grid requires to be >= 10 root chords; LANN at 20: 18.56 measured).
// The surface cells are split evenly between
// the upper and the lower surface (CGridOptions::equal_halves), so that
// surface node i faces node ni − i.
//
// Tip: the last wing station k = nk_wing (y = semispan) is a zero-thickness
// sheet, the C-slice of the tip section with each facing pair of surface
// nodes (i, ni − i) moved onto their common midpoint (bit-identical: the
// coordinate matching of connectivity.cpp makes the sheet interior faces, a
// cut like the wake cut) and the correction decaying away from the wall,
// δ·exp(−t/sheet_decay), t the distance along the j-line (zero at the outer
// boundary). The last wing cell layer k = nk_wing − 1 is the tip cap: a wedge
// from the full section at y_{nk_wing−1} to the sheet. Beyond the tip every
// slice is the sheet slice, at stations growing geometrically from the cap's
// width to span_farfield (KMax, far field). The wall patch is JMin,
// i ∈ [ni_wake, ni − ni_wake), k ∈ [0, nk_wing); KMin is the symmetry plane.
//
// The leading edge of the sheet is a fold: its two neighbouring cells in a
// slice share both edges at that node, so their angles there add up to 360°
// and each is 180° at best. The sheet slice puts the first node of the
// leading-edge j-line on the extension of the sheet's first segment, making
// both angles exactly 180° (a flat corner, accepted by check_grid) instead of
// one re-entrant corner; likewise node m = 2, 4, 8 (m <= nj/4) of that line
// with the segment to sheet node ile − m, so that the up to three coarser
// grids of grid sequencing (every other node line) pass check_grid too.
// (Moving nodes further out bends the leading-edge j-line enough to make
// cells there non-convex.) Grid sequencing needs even cell counts on every
// level, the wall patch's ni_wake and nk_wing included: the paper's
// 160 × 32 × 40 (ni_wake 20, nk_wing 28) coarsens twice, to 80 × 16 × 20 and
// 40 × 8 × 10; a third level would need ni_wake 5 and nk_wing 7 halved.
//
// Spanwise stations on the wing: a two-sided distribution with cell size
// h(η) = min(root_spacing + g·η, tip_spacing + g·(1 − η)) (η = y/semispan),
// the growth g found so that exactly nk_wing cells fit (geometric growth
// ≈ 1 + g from both ends; uniform when the spacings ask for fewer cells).
#pragma once

#include <vector>

#include "mesh/cgrid.hpp"
#include "mesh/grid.hpp"
#include "mesh/wing.hpp"

namespace sdeu {

struct CHGridOptions {
  CGridOptions slice;          // per-slice C-grid (ni, nj, ni_wake, spacings in local chords);
                               // its farfield is replaced by `farfield` in root chords
  int nk = 40;                 // spanwise cells, total
  int nk_wing = 28;            // spanwise cells on the wing (the tip cap included)
  double farfield = 20.0;      // far field distance from each local mid-chord, root chords
  double span_farfield = -1.0; // y of the spanwise far field (root chords); < 0: semispan + farfield
  double root_spacing = 0.04;  // spanwise cell size at the root, fraction of the semispan
  double tip_spacing = 0.01;   // spanwise cell size at the tip (the tip cap's width), same
  double sheet_decay = 0.5;    // decay length of the tip-sheet correction, local chords
};

// Throws std::runtime_error naming the bad option value or the station whose
// slice fails.
Grid make_ch_grid(const Wing &wing, const CHGridOptions &options);

// Node positions 0 = t_0 < ... < t_n = length of the two-sided distribution
// above with end cell sizes h0, h1 (same units as length).
std::vector<double> two_sided_distribution(int n, double h0, double h1, double length);

} // namespace sdeu
