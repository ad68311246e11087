// Cell-quality measures of a structured multi-block grid and a validity check.
//
// Per cell:
//  * volume: 2D the shoelace area of the quad (i,j),(i+1,j),(i+1,j+1),(i,j+1),
//    positive when counter-clockwise; 3D the exact volume of the trilinear
//    hexahedron (2x2x2 Gauss quadrature of the Jacobian determinant, which is
//    of degree 2 in each reference coordinate), positive for a right-handed
//    (i,j,k) ordering.
//  * skewness: equiangle skewness max((θmax−90°)/90°, (90°−θmin)/90°) over the
//    corner angles θ of the quad (3D: of its six faces); 0 for rectangles,
//    1 for a degenerate cell (Fluent / Gambit definition).
//  * aspect ratio: longest over shortest cell edge (4 edges in 2D, 12 in 3D);
//    1 for squares and cubes, infinite for a zero-length edge.
// Validity (check_grid): coordinate arrays of node_count() entries, finite
// coordinates, positive volumes, and positive corner Jacobians, i.e. in 2D the
// cross product of the two edges meeting at each corner (a non-convex, dart
// or bow-tie quad has a corner with a non-positive one), in 3D the triple
// product of the three edges meeting at each corner; a corner Jacobian that
// is zero to round-off (a flat, 180° corner, above −1e-10 of the product of
// the edge lengths) passes, a negative one does not.
#pragma once

#include "mesh/grid.hpp"

#include <cstddef>
#include <string>

namespace sdeu {

// CellIndex is defined in mesh/grid.hpp
struct GridQuality {
  int dim = 2;
  std::size_t cells = 0;
  std::size_t nonpositive_cells = 0; // cells with volume <= 0
  double min_volume = 0.0, max_volume = 0.0, total_volume = 0.0; // 2D: areas
  double max_skewness = 0.0, mean_skewness = 0.0;
  double max_aspect_ratio = 0.0;
  // Block of the smallest cell if some volume is <= 0, else of the most skewed.
  int worst_block = -1;
  CellIndex min_volume_cell, max_volume_cell, max_skewness_cell, max_aspect_ratio_cell;
};

// Throws std::runtime_error (naming the block) on a malformed block: bad dim or
// cell counts, coordinate arrays of the wrong size. Bad cells are counted only.
GridQuality assess_grid(const Grid &grid);

// Throws std::runtime_error on the first problem, naming the block (index and
// name), the cell (i,j[,k]) and the bad value: malformed block, non-finite
// coordinate, zero or negative volume, non-positive corner cross product /
// Jacobian (self-intersecting or non-convex cell).
void check_grid(const Grid &grid);

// Volume (2D: signed area) of cell (i,j,k) of a block of a grid of dimension dim.
double cell_volume(const Block &b, int dim, int i, int j, int k = 0);
// Equiangle skewness and edge aspect ratio of one cell, as above.
double cell_skewness(const Block &b, int dim, int i, int j, int k = 0);
double cell_aspect_ratio(const Block &b, int dim, int i, int j, int k = 0);

// One-line summary for logs.
std::string format_grid_quality(const GridQuality &q);

} // namespace sdeu
