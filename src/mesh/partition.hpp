// The cells of a grid split over MPI ranks, and the local connectivity of one
// rank (PETSc-free; the ghost exchange is parallel/halo.hpp).
//
// Partition: rank r owns a contiguous range of sdeu's natural cell order
// (block by block, i fastest, then j, then k), balanced by cell count. The
// global PETSc numbering of the distributed vectors and matrices is then
// sdeu's own numbering: no permutation, state files are in natural order
// whatever the number of ranks, and one rank is today's code path exactly.
// On the C- and C-H grids the ranges are cut across the slowest index (j
// rings round the airfoil in 2D, k layers along the span in 3D), so the halo
// of a rank is about two index planes per cut.
//
// The local connectivity: every face with an owned L or R, in the global
// face order (interior faces first, boundary faces after, as Connectivity
// requires), and every cell such a face reads (LL, L, R, RR: the two ghost
// layers of the MUSCL stencil, Eq. 17). Local cells are the owned ones first
// (local id = global id − first), then the ghosts in ascending global order.
// Node ids stay global (the coordinates are replicated with the grid), so
// geometry computed on the local connectivity is the global geometry's
// subset bit for bit. The face loops run unchanged on it: the rows of owned
// cells are complete, those of ghosts are partial and are not used.
#pragma once

#include <cstddef>
#include <vector>

#include "mesh/connectivity.hpp"

namespace sdeu {

struct CellRange {
  std::size_t first = 0, end = 0;
  std::size_t size() const { return end - first; }
};

// Rank `rank` of `size`: cells [first, end), the remainder spread over the
// first ranks (sizes differ by one cell at most).
CellRange contiguous_range(std::size_t cells, int rank, int size);

// How the local cells and faces of one rank map to the global ones.
struct LocalNumbering {
  std::size_t owned = 0;                 // local cells [0, owned) are owned
  std::size_t first = 0;                 // global id of local cell 0
  std::vector<int> cell_global;          // global id of every local cell
  std::vector<std::size_t> face_global;  // global id of every local face
  std::size_t ghosts() const { return cell_global.size() - owned; }
};

// The local connectivity of the cells `r` of `global` (see the header).
Connectivity local_connectivity(const Connectivity &global, CellRange r, LocalNumbering *numbering);

} // namespace sdeu
