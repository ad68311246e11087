// Connectivity of a multi-block structured grid, as the face loops need it.
//
// Every cell face appears once, with its two cells L, R and the next cell on
// each side along the same grid line, LL behind L and RR beyond R (the MUSCL
// stencil of Eq. 17), whether that line stays in a block, crosses a block
// interface or the C-grid wake cut. Interfaces are found by matching the node
// coordinates of block-boundary faces, so no kernel, sweep or generator ever
// special-cases topology. Boundary faces have R = −1 and a boundary kind.
//
// Faces carry the global ids of their nodes in the order that makes the area
// vector point from L to R (outward at boundaries); cells carry their corner
// nodes. Geometry is computed from those ids and a coordinate vector
// (geometry.hpp), so the same connectivity serves the mean grid, the moving
// grid and the grid sensitivities.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "mesh/grid.hpp"

namespace sdeu {

constexpr int kNoCell = -1;
constexpr int kInteriorFace = -1;

struct Face {
  std::array<int, 4> cell{kNoCell, kNoCell, kNoCell, kNoCell}; // LL, L, R, RR
  std::array<int, 4> node{-1, -1, -1, -1};                     // 2 used in 2D, 4 in 3D
  int boundary = kInteriorFace;                                // BoundaryKind for R == −1
};

struct Connectivity {
  int dim = 2;
  std::size_t cells = 0, nodes = 0;
  std::vector<Face> faces;                       // interior faces first, then boundary faces
  std::size_t interior_faces = 0;
  std::vector<std::array<int, 8>> cell_nodes;    // 4 (counter-clockwise) in 2D, 8 in 3D
  std::vector<CellIndex> cell_index;             // block and (i,j,k) of each cell, for messages
  std::vector<std::size_t> block_cell_offset, block_node_offset;

  int corners() const { return dim == 2 ? 4 : 8; }
  int face_nodes() const { return dim == 2 ? 2 : 4; }
};

// Builds the connectivity; throws (naming block and cell) on a block-boundary
// face that half-overlaps another one (a mismatched interface). A grid without
// any patches (a Plot3D file as read) takes the C-/H-grid convention: faces on
// j-min that abut nothing are walls. All other unmatched faces are far field
// unless a patch says otherwise.
Connectivity build_connectivity(const Grid &grid);

// Node coordinates of the grid as one vector (x0,y0,z0,x1,...) in the
// connectivity's global node numbering.
std::vector<double> gather_coordinates(const Grid &grid);
void scatter_coordinates(const std::vector<double> &X, Grid &grid);

} // namespace sdeu
