// ∂R/∂q in real arithmetic as NV×NV blocks in block-compressed rows, the
// pattern taken from the face stencils (row L and row R of a face couple to
// LL, L, R, RR; Eq. 17), the values from the same face-Jacobian kernel as the
// PETSc assembly (flux_jacobian.hpp). PETSc-free: the frequency-domain
// operator applies it directly (shifted_operator.hpp) and the preconditioning
// matrix is copied from it (jacobian_assembly.hpp), so the AD pass runs once.
#pragma once

#include <vector>

#include "jacobian/flux_jacobian.hpp"

namespace sdeu {

struct BlockCsr {
  int nv = 0;
  std::vector<int> row; // cells + 1 offsets into col
  std::vector<int> col; // block columns of each row, ascending
  // nv×nv block per entry of col, column-major: entry (m, n) at [n·nv + m],
  // so that a block column times one component is a short vector operation
  // (the operator's product and the ILU's solves are written that way)
  std::vector<double> val;

  std::size_t rows() const { return row.empty() ? 0 : row.size() - 1; }
  // position of block (r, c) in col/val; −1 when (r, c) is not in the pattern
  int find(int r, int c) const;
  const double *block(int k) const { return val.data() + std::size_t(k) * nv * nv; }
  double entry(int k, int m, int n) const { return val[std::size_t(k) * nv * nv + std::size_t(n) * nv + m]; }
};

// The pattern of ∂R/∂q (every stencil cell of every face touching a row,
// and the diagonal), values zero. `first_order`: the stencil of the
// first-order scheme (L, R only), the 5-point (2D) pattern an ILU of the
// first-order Jacobian fills from.
// `values` false: the pattern alone (val left empty).
BlockCsr flow_matrix_pattern(const Connectivity &conn, int nv, bool first_order = false, bool values = true);

// J ← ∂R/∂q(q) on the pattern of flow_matrix_pattern(conn, D + 2, first order?)
// (the scheme's reconstruction order must fit the pattern); J's values are
// allocated here when the pattern was made without them.
template <int D>
void assemble_flow_jacobian(const Connectivity &conn, const Scheme<D> &s, const Geometry<double> &g, const double *q,
                            BlockCsr &J);

// The exact Jacobian J compressed onto the compact pattern P (that of
// flow_matrix_pattern(conn, nv, true): each cell and its face neighbours), a
// preconditioning matrix: the coupling of row r to a cell c two cells away
// along a grid line (the MUSCL stencil's LL or RR) is added to the cell m in
// between, the face neighbour that r and c share. Each block row keeps its
// sum (exact for a constant perturbation), and no second Jacobian pass is
// needed, unlike the first-order Jacobian. A coupling with no such m (none on
// structured grids) goes to the diagonal. Returns P with those values.
BlockCsr compact_jacobian(const BlockCsr &J, BlockCsr P);

// The rule of compact_jacobian as a map: for every entry k of J, the entry
// of the compact pattern P that J's block k is added to. The block ILU can
// factor the compact matrix from J and this map (precond/block_ilu.hpp),
// with no copy of its values.
std::vector<int> compact_map(const BlockCsr &J, const BlockCsr &P);
// P with the values of J lumped by such a map: P's entry to[k] gets J's block k.
BlockCsr lump_blocks(const BlockCsr &J, const std::vector<int> &to, BlockCsr P);

// On one rank's part of a distributed problem (mesh/partition.hpp), whose
// local cells are the owned ones first, then the ghosts:
// the first `rows` block rows of J (the owned rows; their columns still
// index the local cells, ghosts included: the rows are complete) ...
BlockCsr leading_rows(BlockCsr J, std::size_t rows);
// ... and the square part of such rows, the blocks whose column is one of
// them (the rank's diagonal block, which block Jacobi factors).
BlockCsr square_part(const BlockCsr &J);

} // namespace sdeu
