// Face list and MUSCL stencils of a multi-block structured grid; see
// connectivity.hpp. Interfaces are matched geometrically: two block-boundary
// faces are one interior face when their nodes coincide (to 1e-7 of the face
// size). The wake cut of a C-grid is such a self-interface of block 0.
#include "mesh/connectivity.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sdeu {

namespace {

// Corner numbering of a cell: 2D counter-clockwise n0=(i,j), n1=(i+1,j),
// n2=(i+1,j+1), n3=(i,j+1); 3D adds n4..n7 on k+1. Face loops are ordered so
// that the area vector, ½(x_c − x_a)×(x_d − x_b) in 3D or the rotated edge in
// 2D, points out of the cell.
constexpr int kSideCorners2D[4][2] = {{3, 0}, {1, 2}, {0, 1}, {2, 3}};
constexpr int kSideCorners3D[6][4] = {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4},
                                      {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}};

struct SideRef {
  int cell = kNoCell;
  int side = -1;
};

struct BoundaryFaceInfo {
  int cell, side;
  double centroid[3];
  double size;
  bool matched = false;
  bool patched = false;
  int kind = int(BoundaryKind::FarField);
};

int opposite(int side) { return side ^ 1; }

std::string describe_cell(const Grid &grid, const CellIndex &c) {
  std::ostringstream os;
  os << "block " << c.block;
  if (!grid.blocks[c.block].name.empty()) os << " ('" << grid.blocks[c.block].name << "')";
  os << " cell (" << c.i << "," << c.j;
  if (grid.dim == 3) os << "," << c.k;
  os << ")";
  return os.str();
}

} // namespace

std::vector<double> gather_coordinates(const Grid &grid) {
  std::vector<double> X;
  X.reserve(3 * grid.node_count());
  for (const auto &b : grid.blocks)
    for (std::size_t n = 0; n < b.node_count(); ++n) {
      X.push_back(b.x[n]);
      X.push_back(b.y[n]);
      X.push_back(b.z[n]);
    }
  return X;
}

void scatter_coordinates(const std::vector<double> &X, Grid &grid) {
  std::size_t p = 0;
  for (auto &b : grid.blocks)
    for (std::size_t n = 0; n < b.node_count(); ++n) {
      b.x[n] = X[p++];
      b.y[n] = X[p++];
      b.z[n] = X[p++];
    }
}

Connectivity build_connectivity(const Grid &grid) {
  if (grid.dim != 2 && grid.dim != 3)
    throw std::runtime_error("grid dimension " + std::to_string(grid.dim) + " is neither 2 nor 3");
  Connectivity conn;
  conn.dim = grid.dim;
  const int nsides = 2 * grid.dim;
  const int ncorner = conn.corners();
  const int nfacenode = conn.face_nodes();

  // Cells, corners, offsets.
  for (std::size_t b = 0; b < grid.blocks.size(); ++b) {
    const Block &blk = grid.blocks[b];
    if ((grid.dim == 2) != (blk.nk == 0))
      throw std::runtime_error("block " + std::to_string(b) + " has nk = " + std::to_string(blk.nk) +
                               " in a " + std::to_string(grid.dim) + "D grid");
    if (blk.ni < 1 || blk.nj < 1 || blk.x.size() != blk.node_count() || blk.y.size() != blk.node_count() ||
        blk.z.size() != blk.node_count())
      throw std::runtime_error("block " + std::to_string(b) + " has inconsistent sizes");
    conn.block_cell_offset.push_back(conn.cells);
    conn.block_node_offset.push_back(conn.nodes);
    const int nkc = std::max(blk.nk, 1);
    for (int k = 0; k < nkc; ++k)
      for (int j = 0; j < blk.nj; ++j)
        for (int i = 0; i < blk.ni; ++i) {
          std::array<int, 8> cn{};
          const int on = int(conn.nodes);
          cn[0] = on + int(blk.node(i, j, k));
          cn[1] = on + int(blk.node(i + 1, j, k));
          cn[2] = on + int(blk.node(i + 1, j + 1, k));
          cn[3] = on + int(blk.node(i, j + 1, k));
          if (grid.dim == 3) {
            cn[4] = on + int(blk.node(i, j, k + 1));
            cn[5] = on + int(blk.node(i + 1, j, k + 1));
            cn[6] = on + int(blk.node(i + 1, j + 1, k + 1));
            cn[7] = on + int(blk.node(i, j + 1, k + 1));
          } else {
            for (int c = 4; c < 8; ++c) cn[c] = -1;
          }
          conn.cell_nodes.push_back(cn);
          conn.cell_index.push_back({int(b), i, j, k});
        }
    conn.cells += blk.cell_count();
    conn.nodes += blk.node_count();
  }
  const std::vector<double> X = gather_coordinates(grid);

  auto side_nodes = [&](int cell, int side, int *out) {
    for (int a = 0; a < nfacenode; ++a)
      out[a] = conn.cell_nodes[cell][grid.dim == 2 ? kSideCorners2D[side][a] : kSideCorners3D[side][a]];
  };
  (void)ncorner;

  // Neighbours inside blocks; block-boundary faces collected for matching.
  std::vector<SideRef> nb(conn.cells * nsides);
  std::vector<BoundaryFaceInfo> bfaces;
  for (std::size_t c = 0; c < conn.cells; ++c) {
    const CellIndex ci = conn.cell_index[c];
    const Block &blk = grid.blocks[ci.block];
    const int idx[3] = {ci.i, ci.j, ci.k};
    const int n[3] = {blk.ni, blk.nj, std::max(blk.nk, 1)};
    const int stride[3] = {1, blk.ni, blk.ni * blk.nj};
    for (int s = 0; s < nsides; ++s) {
      const int axis = s / 2, dir = (s % 2) ? 1 : -1;
      const int next = idx[axis] + dir;
      if (next >= 0 && next < n[axis]) {
        nb[c * nsides + s] = {int(c) + dir * stride[axis], opposite(s)};
        continue;
      }
      BoundaryFaceInfo f;
      f.cell = int(c);
      f.side = s;
      int fn[4];
      side_nodes(int(c), s, fn);
      for (int d = 0; d < 3; ++d) {
        f.centroid[d] = 0.0;
        for (int a = 0; a < nfacenode; ++a) f.centroid[d] += X[3 * fn[a] + d] / nfacenode;
      }
      f.size = 0.0;
      for (int a = 0; a < nfacenode; ++a) {
        double r2 = 0.0;
        for (int d = 0; d < 3; ++d) r2 += std::pow(X[3 * fn[a] + d] - f.centroid[d], 2);
        f.size = std::max(f.size, std::sqrt(r2));
      }
      // Patches: the two cell indices running along the side (2D: one).
      const int t0 = axis == 0 ? ci.j : ci.i;
      const int t1 = axis == 2 ? ci.j : ci.k;
      for (const auto &p : grid.patches) {
        if (p.block != ci.block || int(p.side) != s) continue;
        const bool in0 = t0 >= p.lo[0] && t0 < p.hi[0];
        const bool in1 = grid.dim == 2 || (t1 >= p.lo[1] && t1 < p.hi[1]);
        if (in0 && in1) {
          f.patched = true;
          f.kind = int(p.kind);
        }
      }
      bfaces.push_back(f);
    }
  }

  // Geometric matching of unpatched block-boundary faces.
  std::vector<int> order;
  double max_size = 0.0;
  for (std::size_t f = 0; f < bfaces.size(); ++f)
    if (!bfaces[f].patched) {
      order.push_back(int(f));
      max_size = std::max(max_size, bfaces[f].size);
    }
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return bfaces[a].centroid[0] < bfaces[b].centroid[0]; });
  auto nodes_coincide = [&](const BoundaryFaceInfo &a, const BoundaryFaceInfo &b, double tol) {
    int na[4], nbn[4];
    side_nodes(a.cell, a.side, na);
    side_nodes(b.cell, b.side, nbn);
    for (int p = 0; p < nfacenode; ++p) {
      bool found = false;
      for (int q = 0; q < nfacenode && !found; ++q) {
        double r2 = 0.0;
        for (int d = 0; d < 3; ++d) r2 += std::pow(X[3 * na[p] + d] - X[3 * nbn[q] + d], 2);
        found = std::sqrt(r2) <= tol;
      }
      if (!found) return false;
    }
    return true;
  };
  const double kMatchTol = 1e-7;
  for (std::size_t oa = 0; oa < order.size(); ++oa) {
    BoundaryFaceInfo &a = bfaces[order[oa]];
    if (a.matched) continue;
    for (std::size_t ob = oa + 1; ob < order.size(); ++ob) {
      BoundaryFaceInfo &b = bfaces[order[ob]];
      if (b.centroid[0] - a.centroid[0] > kMatchTol * max_size + 1e-300) break;
      if (b.matched) continue;
      const double tol = kMatchTol * std::min(a.size, b.size);
      double r2 = 0.0;
      for (int d = 0; d < 3; ++d) r2 += std::pow(a.centroid[d] - b.centroid[d], 2);
      if (std::sqrt(r2) > tol || !nodes_coincide(a, b, tol)) continue;
      a.matched = b.matched = true;
      nb[a.cell * nsides + a.side] = {b.cell, b.side};
      nb[b.cell * nsides + b.side] = {a.cell, a.side};
      break;
    }
  }

  // A face left unmatched whose centroid lies within a tenth of its size of
  // the inside of another unmatched face is a mismatched interface: the
  // blocks touch but their nodes differ (walls and other patched faces are
  // not candidates).
  // Candidates b: within a.size + b.size of a's centroid (a point of b's
  // face lies within b.size of b's centroid), so within a.size + max_size in
  // x: a window of `order`, sorted by x, found by bisection (a scan of every
  // face for every unmatched one took 6 % of a LANN lfd run, 14 000 far-field
  // faces each against all).
  const auto centroid_x_below = [&](int f, double x) { return bfaces[f].centroid[0] < x; };
  for (std::size_t oa = 0; oa < order.size(); ++oa) {
    const BoundaryFaceInfo &a = bfaces[order[oa]];
    if (a.matched) continue;
    const double reach = a.size + max_size;
    const std::size_t first = std::size_t(
        std::lower_bound(order.begin(), order.end(), a.centroid[0] - reach, centroid_x_below) - order.begin());
    for (std::size_t ob = first; ob < order.size() && bfaces[order[ob]].centroid[0] <= a.centroid[0] + reach; ++ob) {
      const BoundaryFaceInfo &b = bfaces[order[ob]];
      if (ob == oa || b.matched || std::abs(b.centroid[0] - a.centroid[0]) > b.size + a.size) continue;
      double r2 = 0.0;
      for (int d = 0; d < 3; ++d) r2 += (a.centroid[d] - b.centroid[d]) * (a.centroid[d] - b.centroid[d]);
      if (r2 > (a.size + b.size) * (a.size + b.size)) continue;
      int bn[4];
      side_nodes(b.cell, b.side, bn);
      // distance of a's centroid to b's face: 2D segment, 3D plane within b's extent
      double dist;
      if (grid.dim == 2) {
        const double *p0 = &X[3 * bn[0]], *p1 = &X[3 * bn[1]];
        const double ex = p1[0] - p0[0], ey = p1[1] - p0[1];
        const double L2 = ex * ex + ey * ey;
        double t = ((a.centroid[0] - p0[0]) * ex + (a.centroid[1] - p0[1]) * ey) / L2;
        if (t <= 0.01 || t >= 0.99) continue;
        dist = std::hypot(a.centroid[0] - (p0[0] + t * ex), a.centroid[1] - (p0[1] + t * ey));
      } else {
        // a's centroid must project strictly inside b's quadrilateral (5 % of
        // its smallest edge away from every edge), and lie on its plane
        const double *p[4] = {&X[3 * bn[0]], &X[3 * bn[1]], &X[3 * bn[2]], &X[3 * bn[3]]};
        double d1[3], d2[3], sv[3];
        for (int d = 0; d < 3; ++d) d1[d] = p[2][d] - p[0][d], d2[d] = p[3][d] - p[1][d];
        sv[0] = d1[1] * d2[2] - d1[2] * d2[1];
        sv[1] = d1[2] * d2[0] - d1[0] * d2[2];
        sv[2] = d1[0] * d2[1] - d1[1] * d2[0];
        const double ns = std::sqrt(sv[0] * sv[0] + sv[1] * sv[1] + sv[2] * sv[2]);
        bool inside = ns > 0.0;
        double min_edge = 1e300;
        for (int e = 0; e < 4; ++e) {
          const double *u = p[e], *v = p[(e + 1) % 4];
          double ed[3];
          for (int d = 0; d < 3; ++d) ed[d] = v[d] - u[d];
          min_edge = std::min(min_edge, std::sqrt(ed[0] * ed[0] + ed[1] * ed[1] + ed[2] * ed[2]));
        }
        for (int e = 0; e < 4 && inside; ++e) {
          const double *u = p[e], *v = p[(e + 1) % 4];
          double ed[3], w[3];
          for (int d = 0; d < 3; ++d) ed[d] = v[d] - u[d], w[d] = a.centroid[d] - u[d];
          const double c[3] = {ed[1] * w[2] - ed[2] * w[1], ed[2] * w[0] - ed[0] * w[2], ed[0] * w[1] - ed[1] * w[0]};
          const double el = std::sqrt(ed[0] * ed[0] + ed[1] * ed[1] + ed[2] * ed[2]);
          inside = (c[0] * sv[0] + c[1] * sv[1] + c[2] * sv[2]) / (ns * el) > 0.05 * min_edge;
        }
        if (!inside) continue;
        dist = std::abs(sv[0] * (a.centroid[0] - b.centroid[0]) + sv[1] * (a.centroid[1] - b.centroid[1]) +
                        sv[2] * (a.centroid[2] - b.centroid[2])) / ns;
      }
      if (dist < 0.1 * a.size)
        throw std::runtime_error("mismatched block interface: face " + std::string(block_side_name(BlockSide(a.side))) +
                                 " of " + describe_cell(grid, conn.cell_index[a.cell]) + " lies on face " +
                                 block_side_name(BlockSide(b.side)) + " of " +
                                 describe_cell(grid, conn.cell_index[b.cell]) + " but their nodes differ");
    }
  }

  // Interior faces: one per neighbour pair, each cell owning the faces where
  // it is L (its max sides inside a block; across interfaces the lower cell id,
  // or the lower side for a self-abutting cell).
  auto make_face = [&](int L, int sL, int R, int sR, int kind) {
    Face f;
    f.cell[1] = L;
    f.cell[2] = R;
    f.cell[0] = nb[L * nsides + opposite(sL)].cell;
    f.cell[3] = R == kNoCell ? kNoCell : nb[R * nsides + opposite(sR)].cell;
    int fn[4];
    side_nodes(L, sL, fn);
    for (int a = 0; a < nfacenode; ++a) f.node[a] = fn[a];
    f.boundary = kind;
    return f;
  };
  // room for every face at once (each interior face is seen from its two
  // sides): the growth of a vector of ~600 k faces was a third of this
  // function's time on the LANN grid (perf)
  conn.faces.reserve(conn.cells * nsides / 2 + bfaces.size());
  for (std::size_t c = 0; c < conn.cells; ++c)
    for (int s = 0; s < nsides; ++s) {
      const SideRef r = nb[c * nsides + s];
      if (r.cell == kNoCell) continue;
      const bool owner = r.cell > int(c) || (r.cell == int(c) && r.side > s);
      if (owner) conn.faces.push_back(make_face(int(c), s, r.cell, r.side, kInteriorFace));
    }
  conn.interior_faces = conn.faces.size();

  const bool no_patches = grid.patches.empty();
  for (const auto &f : bfaces) {
    if (f.matched) continue;
    int kind = f.kind;
    if (!f.patched && no_patches && f.side == int(BlockSide::JMin)) kind = int(BoundaryKind::Wall);
    conn.faces.push_back(make_face(f.cell, f.side, kNoCell, -1, kind));
  }
  return conn;
}

} // namespace sdeu
