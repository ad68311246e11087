// What lies beyond each block side, as rectangles: boundary ranges (wall,
// far field, symmetry) and 1-to-1 interfaces with a donor block and an index
// transform. This is the form multi-block file formats store topology in
// (CGNS ZoneBC_t / GridConnectivity1to1_t, SIDS sections 9.3 and 8.2); sdeu
// itself finds interfaces by matching coordinates (connectivity.hpp), so the
// rectangles are derived from a Connectivity here and, read from a file,
// checked against one.
//
// Index conventions (0-based node indices; CGNS adds 1): a NodeRange holds
// the first and last node of a rectangle, both included, (i, j, k) with k = 0
// in 2D. The transform of an interface is CGNS's: entry m (m < dim) is ±(a+1)
// when receiver index m runs along donor index a, in the same (+) or the
// opposite (−) direction; the donor node of receiver node v is
//   donor(v) = T·(v − range.begin) + donor_range.begin,  (T·v)[|T_m|−1] += sign(T_m) v_m,
// and stepping out of the receiver across its side steps into the donor.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "mesh/connectivity.hpp"
#include "mesh/grid.hpp"

namespace sdeu {

struct NodeRange {
  std::array<int, 3> begin{0, 0, 0}, end{0, 0, 0};
};

struct BoundaryRange {
  int block = 0;
  BlockSide side = BlockSide::JMin;
  NodeRange range;
  BoundaryKind kind = BoundaryKind::FarField;
};

struct OneToOne {
  int block = 0, donor = 0;
  BlockSide side = BlockSide::IMin;
  NodeRange range, donor_range;
  std::array<int, 3> transform{1, 2, 3};
};

struct BlockFaces {
  std::vector<BoundaryRange> boundaries;
  std::vector<OneToOne> interfaces; // each interface twice, once from each side
};

// Every block-boundary face of the grid, grouped into maximal rectangles
// (greedy, along the first then the second index of each side) of one
// boundary kind or one donor block and transform. Boundary kinds are those
// the connectivity gives, so the faces it treats as far field by default
// (and the j-min walls of a grid without patches) are listed explicitly.
BlockFaces block_faces(const Grid &grid, const Connectivity &conn);

// The donor node of receiver node v under interface c (see the header).
std::array<int, 3> donor_node(const OneToOne &c, const std::array<int, 3> &v, int dim);

// The side of `block` a node range lies on (the one index that is constant
// and at 0 or at its last node); throws naming `what` if there is none.
BlockSide range_side(const Block &block, const NodeRange &r, int dim, const std::string &what);

// Checks that the connectivity pairs every receiver face of every interface
// with its donor face (the cell pairs of interior faces); throws naming both
// blocks and the first face that is a boundary face or paired elsewhere.
void check_interfaces(const Grid &grid, const Connectivity &conn, const std::vector<OneToOne> &interfaces);

// Makes the nodes that interfaces pair bitwise equal (a file written in
// single precision, or by a generator that computed the two sides apart), so
// that the coordinate matching of build_connectivity finds them: every group
// of paired nodes takes the coordinates of its member in the lowest block
// (then lowest node). Throws naming both blocks and nodes when a pair lies
// farther apart than 1 % of the shortest grid edge at the receiver node, and
// when a donor node lies outside its block. Returns the nodes moved.
std::size_t snap_interfaces(Grid &grid, const std::vector<OneToOne> &interfaces);

} // namespace sdeu
