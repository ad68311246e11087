// Two-block algebraic H-grid around the biconvex parabolic-arc airfoil
// y = ±2·τ·x·(1−x), x ∈ [0,1] (sharp leading and trailing edges), as used
// for the supersonic (M = 1.4) test case of Kreiselmaier & Laschka (2000),
// "Small disturbance Euler equations: efficient and accurate tool for
// unsteady load prediction", J. Aircraft 37(5): "two blocks with 120×30
// cells each and with 60 cells on every side of the airfoil".
//
// Layout (all lengths in chords, LE at x = 0, TE at x = 1):
//   block 0 "upper": y ≥ 0; i runs with +x (upstream → downstream), j = 0 is
//     the line y = 0 upstream/downstream of the airfoil and the upper surface
//     on x ∈ [0,1]; j = nj is the outer boundary y = +height.
//   block 1 "lower": the mirror image y → −y of block 0 with i reversed, so i
//     runs with −x (downstream → upstream); j = 0 is y = 0 / the lower surface,
//     j = nj the outer boundary y = −height. Reversing i (not j) keeps j = 0 on
//     the airfoil in both blocks and makes every cell counter-clockwise
//     (positive shoelace area of nodes (i,j),(i+1,j),(i+1,j+1),(i,j+1)).
// The j = 0 nodes off the airfoil are bit-identical in both blocks (y = +0.0)
// so the coordinate-matching pass finds the block interface; each block gets a
// Wall patch on jmin covering exactly its ni_airfoil airfoil cells; all other
// block faces are far field (inflow, outflow, outer boundary).
//
// Default domain for M = 1.4: the upstream boundary at x = −1.5 (nothing
// travels upstream in supersonic flow with an attached LE shock; 1.5 chords is
// margin for the unsteady cases), outflow at x = 2.5, outer boundary at
// |y| = 3. The Mach lines have slope dx/dy = sqrt(M²−1) ≈ 0.98, so the LE
// wave reaches |y| = 3 only at x ≈ 2.9 > 2.5: every wave from the airfoil
// leaves through the supersonic outflow, and the outer boundary sees
// undisturbed flow only (no reflection can reach the airfoil).
//
// Spacing: Vinokur (1983, J. Comput. Phys. 50) tanh stretching, two-sided on
// the airfoil (le_spacing, te_spacing), one-sided upstream/downstream with the
// same spacing at the LE/TE, one-sided in j with wall_spacing at y = 0.
// Vinokur's functions fit the slope of the point distribution at the ends, so
// the first intervals come out within ~10 % of the spacings asked for (default
// grid: 0.0052 at LE/TE, 0.0108 at the wall).
// Grid lines start normal to the surface and bend back to vertical within
// about orthogonal_blend chords (an algebraic shear x −= y_s'·d·e^{−d/b}·(1−η));
// at the sharp LE/TE the average of the two surface slopes is used.
#pragma once

#include "mesh/grid.hpp"

namespace sdeu {

struct HGridOptions {
  double thickness = 0.03;     // τ: thickness ratio; surface y = ±2τx(1−x); > 0
  int ni = 120;                // cells along x in each block
  int ni_airfoil = 60;         // of these, cells on the airfoil x ∈ [0,1]
  int ni_upstream = -1;        // cells upstream of the LE; −1: share the
                               // ni − ni_airfoil off-airfoil cells by length
  int nj = 30;                 // cells from y = 0 to the outer boundary
  double x_upstream = -1.5;    // inflow boundary (chords)
  double x_downstream = 2.5;   // outflow boundary (chords)
  double height = 3.0;         // outer boundary at |y| = height (chords)
  double le_spacing = 0.005;   // x spacing at the leading edge (chords)
  double te_spacing = 0.005;   // x spacing at the trailing edge (chords)
  double wall_spacing = 0.01;  // first spacing off y = 0 / the wall (chords)
  double orthogonal_blend = 0.1; // decay length of the wall-normal shear;
                                 // 0: plain vertical grid lines
};

// Cells upstream of the LE that make_parabolic_h_grid uses for these options
// (resolves ni_upstream = −1).
int h_grid_upstream_cells(const HGridOptions &opt);

// Throws std::runtime_error naming the option and its bad value; the result
// has passed check_grid (grid_quality.hpp).
Grid make_parabolic_h_grid(const HGridOptions &opt = HGridOptions{});

} // namespace sdeu
