// Structured multi-block grids: node coordinates per block, boundary patches.
//
// A block holds (ni+1) x (nj+1) x (nk+1) nodes for ni x nj x nk cells. A 2D grid
// (dim == 2) has nk == 0: one node plane, z == 0, and ni x nj cells. Node (i,j,k)
// of a block sits at index i + (ni+1)*(j + (nj+1)*k) of x, y, z.
//
// Boundary kinds are set per patch by whoever makes the grid (generator or
// user); faces of a block boundary that abut another block (or the same block,
// as across the C-grid wake cut) are found by matching node coordinates in
// connectivity.cpp, so no patch is needed for them.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace sdeu {

enum class BlockSide { IMin = 0, IMax = 1, JMin = 2, JMax = 3, KMin = 4, KMax = 5 };

// Symmetry: a slip plane that is not part of the body (the side walls of a
// one-layer 3D extrusion, a symmetry plane of a half wing): same boundary
// state as a wall, but no loads or surface pressure are taken there.
enum class BoundaryKind { Wall = 0, FarField = 1, Symmetry = 2 };

const char *boundary_kind_name(BoundaryKind k);
const char *block_side_name(BlockSide s);

// A cell of a grid, for messages and output: block and (i, j, k), k = 0 in 2D.
struct CellIndex {
  int block = -1;
  int i = -1, j = -1, k = -1;
};

struct Block {
  std::string name;
  int ni = 0, nj = 0, nk = 0;  // cell counts; nk == 0 in 2D
  std::vector<double> x, y, z; // node coordinates

  int nodes_i() const { return ni + 1; }
  int nodes_j() const { return nj + 1; }
  int nodes_k() const { return nk + 1; }
  std::size_t node_count() const { return std::size_t(ni + 1) * (nj + 1) * (nk + 1); }
  std::size_t cell_count() const { return std::size_t(ni) * nj * (nk > 0 ? nk : 1); }
  std::size_t node(int i, int j, int k = 0) const {
    return std::size_t(i) + std::size_t(ni + 1) * (std::size_t(j) + std::size_t(nj + 1) * k);
  }
  void resize(int ni_, int nj_, int nk_) {
    ni = ni_; nj = nj_; nk = nk_;
    x.assign(node_count(), 0.0); y.assign(node_count(), 0.0); z.assign(node_count(), 0.0);
  }
};

// A rectangle of cell faces on one side of a block, [lo, hi) in the two cell
// indices that run along that side (i/j/k in that order, the side's own index
// left out). Faces of a block boundary that no patch covers and that abut no
// other face are far field.
struct BoundaryPatch {
  int block = 0;
  BlockSide side = BlockSide::JMin;
  std::array<int, 2> lo{0, 0}, hi{0, 0};
  BoundaryKind kind = BoundaryKind::Wall;
};

struct Grid {
  int dim = 2;
  std::vector<Block> blocks;
  std::vector<BoundaryPatch> patches;

  std::size_t cell_count() const {
    std::size_t n = 0;
    for (const auto &b : blocks) n += b.cell_count();
    return n;
  }
  std::size_t node_count() const {
    std::size_t n = 0;
    for (const auto &b : blocks) n += b.node_count();
    return n;
  }
};

} // namespace sdeu
