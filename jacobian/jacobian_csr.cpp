#include "jacobian/jacobian_csr.hpp"

#include <algorithm>
#include <stdexcept>

namespace sdeu {

int BlockCsr::find(int r, int c) const {
  const int *first = col.data() + row[r], *last = col.data() + row[r + 1];
  const int *p = std::lower_bound(first, last, c);
  return p != last && *p == c ? int(p - col.data()) : -1;
}

BlockCsr flow_matrix_pattern(const Connectivity &conn, int nv, bool first_order, bool values) {
  // every row collects its own cell and the stencil cells of the faces it
  // touches (at most 1 + 2·dim faces × 4 cells), in one flat array with
  // room counted first; then each row is sorted and its duplicates dropped
  const int k0 = first_order ? 1 : 0, k1 = first_order ? 3 : 4;
  std::vector<int> start(conn.cells + 1, 0);
  for (std::size_t c = 0; c < conn.cells; ++c) start[c + 1] = 1;
  for (const Face &f : conn.faces)
    for (int r : {f.cell[1], f.cell[2]})
      if (r != kNoCell)
        for (int k = k0; k < k1; ++k) start[r + 1] += f.cell[k] != kNoCell;
  for (std::size_t c = 0; c < conn.cells; ++c) start[c + 1] += start[c];
  std::vector<int> buf(start.back()), fill(start.begin(), start.end() - 1);
  for (std::size_t c = 0; c < conn.cells; ++c) buf[fill[c]++] = int(c);
  for (const Face &f : conn.faces)
    for (int r : {f.cell[1], f.cell[2]})
      if (r != kNoCell)
        for (int k = k0; k < k1; ++k)
          if (f.cell[k] != kNoCell) buf[fill[r]++] = f.cell[k];
  BlockCsr J;
  J.nv = nv;
  J.row.assign(conn.cells + 1, 0);
  J.col.reserve(buf.size());
  for (std::size_t c = 0; c < conn.cells; ++c) {
    const auto first = buf.begin() + start[c], last = buf.begin() + start[c + 1];
    std::sort(first, last);
    J.col.insert(J.col.end(), first, std::unique(first, last));
    J.row[c + 1] = int(J.col.size());
  }
  if (values) J.val.assign(std::size_t(J.row.back()) * nv * nv, 0.0);
  return J;
}

template <int D>
void assemble_flow_jacobian(const Connectivity &conn, const Scheme<D> &s, const Geometry<double> &g, const double *q,
                            BlockCsr &J) {
  constexpr int NV = D + 2;
  if (J.nv != NV || J.rows() != conn.cells) throw std::logic_error("assemble_flow_jacobian: pattern of another grid");
  // zeroed (and allocated, for a pattern made without values: one pass over
  // the largest array of an lfd set-up instead of two)
  J.val.assign(J.col.size() * NV * NV, 0.0);
  auto block = [&](int r, int c) {
    const int pos = J.find(r, c);
    if (pos < 0) throw std::logic_error("assemble_flow_jacobian: stencil cell outside the pattern");
    return J.val.data() + std::size_t(pos) * NV * NV;
  };
  for_each_face_jacobian<D>(conn, s, g, q, [&](std::size_t, const FaceJacobian<D> &F) { add_face_blocks<D>(F, block); });
}

template void assemble_flow_jacobian<2>(const Connectivity &, const Scheme<2> &, const Geometry<double> &,
                                        const double *, BlockCsr &);
template void assemble_flow_jacobian<3>(const Connectivity &, const Scheme<3> &, const Geometry<double> &,
                                        const double *, BlockCsr &);

std::vector<int> compact_map(const BlockCsr &J, const BlockCsr &P) {
  if (J.nv != P.nv || J.rows() != P.rows())
    throw std::invalid_argument("compact_jacobian: the compact pattern is not that of the Jacobian's grid");
  std::vector<int> to(J.col.size());
  for (std::size_t r = 0; r < J.rows(); ++r) {
    const int diag = P.find(int(r), int(r));
    for (int k = J.row[r]; k < J.row[r + 1]; ++k) {
      const int c = J.col[k];
      int t = P.find(int(r), c);
      for (int q = P.row[r]; t < 0 && q < P.row[r + 1]; ++q) // the face neighbour between r and c
        if (P.col[q] != int(r) && P.find(P.col[q], c) >= 0) t = q;
      to[k] = t < 0 ? diag : t;
    }
  }
  return to;
}

BlockCsr compact_jacobian(const BlockCsr &J, BlockCsr P) {
  const std::vector<int> to = compact_map(J, P);
  return lump_blocks(J, to, std::move(P));
}

BlockCsr lump_blocks(const BlockCsr &J, const std::vector<int> &to, BlockCsr P) {
  if (to.size() != J.col.size() || J.nv != P.nv) throw std::invalid_argument("lump_blocks: a map of another matrix");
  for (int t : to)
    if (t < 0 || std::size_t(t) >= P.col.size()) throw std::invalid_argument("lump_blocks: a map outside the pattern");
  const std::size_t nb = std::size_t(J.nv) * J.nv;
  P.val.assign(P.col.size() * nb, 0.0);
  for (std::size_t k = 0; k < J.col.size(); ++k) {
    const double *a = J.block(int(k));
    double *d = P.val.data() + std::size_t(to[k]) * nb;
    for (std::size_t e = 0; e < nb; ++e) d[e] += a[e];
  }
  return P;
}

BlockCsr leading_rows(BlockCsr J, std::size_t rows) {
  if (rows > J.rows()) throw std::invalid_argument("leading_rows: more rows than the matrix has");
  const std::size_t nb = std::size_t(J.nv) * J.nv, blocks = std::size_t(J.row[rows]);
  J.row.resize(rows + 1);
  J.col.resize(blocks);
  if (!J.val.empty()) J.val.resize(blocks * nb);
  return J;
}

BlockCsr square_part(const BlockCsr &J) {
  const std::size_t nb = std::size_t(J.nv) * J.nv, n = J.rows();
  BlockCsr S;
  S.nv = J.nv;
  S.row.assign(n + 1, 0);
  for (std::size_t r = 0; r < n; ++r) {
    for (int k = J.row[r]; k < J.row[r + 1]; ++k) {
      if (std::size_t(J.col[k]) >= n) continue;
      S.col.push_back(J.col[k]);
      if (!J.val.empty()) S.val.insert(S.val.end(), J.block(k), J.block(k) + nb);
    }
    S.row[r + 1] = int(S.col.size());
  }
  return S;
}

} // namespace sdeu
