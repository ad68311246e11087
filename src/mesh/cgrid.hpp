// Single-block C-grid around an airfoil (2D: dim = 2, nk = 0, z = 0).
//
// Index layout: i runs from the downstream end of the lower wake branch
// upstream along the wake cut to the trailing edge (i = ni_wake), clockwise
// around the body — lower surface, leading edge, upper surface — back to the
// trailing edge (i = ni − ni_wake) and downstream along the upper wake branch
// to i = ni. j = 0 is the surface plus the wake cut, j = nj the outer
// boundary. With j pointing away from the body this i direction makes every
// cell counter-clockwise: the shoelace area of nodes (i,j),(i+1,j),(i+1,j+1),
// (i,j+1) is positive. Lower and upper wake nodes (i,0) and (ni−i,0) are
// bit-identical (one array is written to both), so the coordinate-matching
// pass of connectivity.cpp finds the cut. One Wall patch on JMin covers the
// airfoil cells [ni_wake, ni − ni_wake); the wake and the outer faces get no
// patch (unmatched, uncovered faces are far field).
//
// Construction:
//  * surface nodes: equidistribution of a size field h(s) = min(le_spacing +
//    g·d_LE, te_spacing + g·d_TE, band_spacing + g·d_band) over the arc
//    length (d = distance along the surface from the LE, the TE and the
//    optional band x ∈ [band_x0, band_x1], x in chords), the growth g found
//    by bisection so that the field holds exactly the ni − 2·ni_wake surface
//    cells (neighbouring cells then differ by a ratio ≈ 1 + g; a request
//    needing g > 0.5 throws). The LE point and the corners of a blunt base
//    are nodes.
//  * wake: ni_wake cells along the horizontal line y = y_TE from the TE to
//    x = x_TE + farfield, geometric from the mean of the two TE surface cells.
//  * outer boundary: semicircle of radius farfield about the mid-chord point
//    ((x_LE + x_TE)/2, y_TE) ahead, straight lines y = y_TE ± farfield aft to
//    x = x_TE + farfield, closed by the vertical outflow lines i = 0, ni
//    (so every outer node is >= farfield from mid-chord; the far-field
//    boundary condition error depends on the distance from the airfoil's
//    centre, not its nose). Each j = 0 node is paired with an outer node at
//    the fraction outer_blend·(its own arc/wake-length fraction) +
//    (1 − outer_blend)·(index fraction) of that boundary: some LE/TE
//    clustering reaches the far field without starving the rest of it.
//  * wanted j-line directions at j = 0: the surface normal; (0, ∓1) on the
//    wake cut. A sharp TE is a slightly concave corner of each half of the
//    field, where surface normals converge onto the wake lines: there the
//    directions turn to the wake normal over max(te_normal_blend, 0.75·θ·
//    normal_blend) of surface length, θ the surface-to-wake normal angle (so
//    lines do not cross). A blunt base is a 90° concave corner: its direction
//    is the bisector (1, ∓1)/√2, reached from the wake normal over
//    max(te_normal_blend, 0.75·(π/4)·normal_blend) of wake length.
//  * initial grid: two-boundary transfinite interpolation with a normal
//    (Hermite-like) term, r = r₀ + f(r₁ − r₀) + f e^{−t/δ}(L n − (r₁ − r₀)),
//    f = t/L from a geometric distribution of first cell S along each line of
//    length L, δ = normal_blend: lines leave j = 0 along n with first cells S
//    and bend into the straight line to their outer node. S = wall_spacing
//    on the airfoil, wall_spacing·(1 + wake_spacing_growth·(x − x_TE)) on the
//    wake (fine at the TE, no extreme aspect ratios far downstream).
//  * elliptic smoothing (elliptic.hpp, smoothing_iterations > 0): TTM with
//    background controls from the initial grid and Steger–Sorenson wall
//    control towards the same directions and first-cell heights; all
//    boundary nodes fixed. The wall control also acts on the wake cut near
//    the TE (orthogonal on both branches: lines cross the cut without a
//    kink), fading out beyond wake_control_length.

#pragma once

#include <vector>

#include "mesh/airfoil.hpp"
#include "mesh/elliptic.hpp"
#include "mesh/grid.hpp"

namespace sdeu {

struct CGridOptions {
  int ni = 180;              // total cells along the C (wake + airfoil + wake)
  int ni_wake = 20;          // cells on each wake branch
  int nj = 30;               // cells from the wall/wake cut to the outer boundary
  double farfield = 20.0;    // outer boundary distance (chords)
  double wall_spacing = 0.004;  // first-cell height at the airfoil (chords)
  double le_spacing = 0.0025;   // surface cell size at the leading edge
  double te_spacing = 0.004;    // surface cell size at the trailing edge
  double band_x0 = -1, band_x1 = -1; // optional clustering band x ∈ [band_x0, band_x1]
                                     // on both surfaces; off when band_x0 < 0
  double band_spacing = 0.004;       // surface cell size inside the band
  double wake_spacing_growth = 1.0;  // wake-cut normal spacing growth per chord downstream
  double outer_blend = 0.5;          // outer node placement, see above, in [0,1]
  double normal_blend = 0.5;         // initial grid lines leave the wall normally for ~this distance
  double te_normal_blend = 0.05;     // min. length over which the wanted j-line directions turn
                                     // from the TE direction to the surface/wake normal
  double wake_control_length = 1.0;  // wall (orthogonality) control on the wake cut: full up to
                                     // this distance from the TE, cosine taper to 0 at twice it
  bool equal_halves = false;         // (ni − 2·ni_wake)/2 cells on each side of the LE, so that
                                     // surface node i faces node ni − i (the C-H tip sheet,
                                     // chgrid.hpp); needs a sharp trailing edge
  int smoothing_iterations = 300;    // elliptic iteration cap; 0: algebraic grid only
  double smoothing_tolerance = 1e-5; // elliptic convergence (max move / local spacing)
  EllipticOptions elliptic;          // further smoothing settings (decay factors, relaxation,
                                     // control limits); make_c_grid overrides its max_iterations,
                                     // tolerance, wall spacing and wall normals from the above
};

// Cell index of the trailing edge on the lower/upper branch.
inline int c_grid_te_lower(const CGridOptions &o) { return o.ni_wake; }
inline int c_grid_te_upper(const CGridOptions &o) { return o.ni - o.ni_wake; }

// Throws std::runtime_error naming the bad option value, or naming block 0
// and cell (i,j) if a cell of zero or negative area appears.
Grid make_c_grid(const AirfoilGeometry &airfoil, const CGridOptions &options);

// Positions 0 = t_0 < ... < t_n = length with t_1 = first and a constant
// ratio t_{k+1} − t_k = r (t_k − t_{k−1}) (r < 1 allowed). Throws unless
// 0 < first < length and n >= 1.
std::vector<double> geometric_distribution(int n, double first, double length);

} // namespace sdeu
