// The cells of a grid split over MPI ranks, and the local connectivity of one
// rank (PETSc-free; the ghost exchange is parallel/halo.hpp).
//
// Partition (partition_cells): the cells are ordered by one index
// direction, cut into ranges balanced by cell count, and each range is
// ordered back in sdeu's natural order (block by block, i fastest, then j,
// then k). Cut "natural" is today's contiguous range of the natural order
// (on the C- and C-H grids a cut across the slowest index: j rings round the
// airfoil in 2D, k layers along the span in 3D). Cuts "i", "j", "k" are slabs
// along that index; two letters, e.g. "jk", bisect along the first (on the
// C-H grid j: the cells near the wing from the outer ones), then cut each
// half into slabs along the second (k: along the span). Why the cut matters:
// block Jacobi and ASM lose the coupling across it, and their iteration
// counts grow with it (bench/results/mpi_scaling.md, LANN section).
//
// Numbering: a cell keeps its natural id (cell_global: grids, state files,
// outputs, messages), and has a PETSc id, the index of its rows in the
// distributed vectors and matrices: rank 0's cells first, then rank 1's, each
// rank's in natural order. For "natural" both are the same (no permutation,
// one rank is today's code path exactly).
//
// The local connectivity: every face with an owned L or R, in the global
// face order (interior faces first, boundary faces after, as Connectivity
// requires), and every cell such a face reads (LL, L, R, RR: the two ghost
// layers of the MUSCL stencil, Eq. 17). Local cells are the owned ones first
// (PETSc id = first + local id), then the ghosts in ascending PETSc id (the
// column order of an MPIBAIJ matrix's off-diagonal part). Node ids stay
// global (the coordinates are replicated with the grid), so geometry computed
// on the local connectivity is the global geometry's subset bit for bit. The
// face loops run unchanged on it: the rows of owned cells are complete, those
// of ghosts are partial and are not used.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "mesh/connectivity.hpp"

namespace sdeu {

// The cut: natural (first = 0), slabs along one index (first = 'i', 'j' or
// 'k', then = 0), or halves along `first` each cut into slabs along `then`.
struct PartitionCut {
  char first = 0, then = 0;
  bool natural() const { return first == 0; }
};
// "natural", "i", "j", "k", or two different of them ("ji": halves along j,
// then slabs along i); anything else throws std::invalid_argument naming it
PartitionCut parse_partition_cut(const std::string &name);
std::string partition_cut_name(PartitionCut cut);

// Which cells each rank owns, and the PETSc numbering (see the header).
struct CellPartition {
  std::vector<int> natural_of_petsc;  // natural id of each PETSc id; empty: the identity
  std::vector<int> petsc_of_natural;  // its inverse; empty: the identity
  std::vector<std::size_t> offset;    // rank r owns PETSc ids [offset[r], offset[r + 1])
  bool identity() const { return natural_of_petsc.empty(); }
  int petsc(int natural) const { return identity() ? natural : petsc_of_natural[std::size_t(natural)]; }
  int natural(int petsc) const { return identity() ? petsc : natural_of_petsc[std::size_t(petsc)]; }
};

// `size` ranks; sizes differ by one cell at most.
CellPartition partition_cells(const Connectivity &global, int size, PartitionCut cut);

// How the local cells and faces of one rank map to the global ones.
struct LocalNumbering {
  std::size_t owned = 0;                 // local cells [0, owned) are owned
  std::size_t first = 0;                 // PETSc id of local cell 0
  std::vector<int> cell_global;          // natural id of every local cell
  std::vector<int> cell_petsc;           // PETSc id of every local cell
  std::vector<std::size_t> face_global;  // global id of every local face
  std::vector<int> natural_of_petsc;     // of every cell of the grid; empty: the identity
  std::size_t ghosts() const { return cell_global.size() - owned; }
};

// The local connectivity of rank `rank`'s cells of `global` (see the header).
Connectivity local_connectivity(const Connectivity &global, const CellPartition &partition, int rank,
                                LocalNumbering *numbering);

} // namespace sdeu
