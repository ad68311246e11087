// Boundary ranges and 1-to-1 interfaces of block sides; see block_faces.hpp.
// A side of a block is a grid of faces indexed by its two tangential cell
// indices (t0 < t1 in i, j, k order; one in 2D). Each face gets a key (its
// boundary kind, or the donor block and the affine index map onto it), and
// faces of one key are grouped into rectangles.
#include "mesh/block_faces.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <unordered_set>

namespace sdeu {

namespace {

using Index = std::array<int, 3>;

Index node_counts(const Block &b) { return {b.ni + 1, b.nj + 1, b.nk + 1}; }
Index cell_counts(const Block &b) { return {b.ni, b.nj, std::max(b.nk, 1)}; }

Index node_ijk(const Block &b, std::size_t local) {
  const int ni = b.ni + 1, nj = b.nj + 1;
  return {int(local % ni), int((local / ni) % nj), int(local / (std::size_t(ni) * nj))};
}

std::size_t global_node(const Connectivity &conn, const Grid &g, int block, const Index &v) {
  return conn.block_node_offset[block] + g.blocks[block].node(v[0], v[1], v[2]);
}

int global_cell(const Connectivity &conn, const Block &b, int block, const Index &c) {
  return int(conn.block_cell_offset[block] + std::size_t(c[0]) + std::size_t(b.ni) * (c[1] + std::size_t(b.nj) * c[2]));
}

// tangential axes of a side's axis a (the second is unused in 2D)
std::array<int, 2> tangential(int a) { return a == 0 ? std::array<int, 2>{1, 2} : a == 1 ? std::array<int, 2>{0, 2} : std::array<int, 2>{0, 1}; }

std::string block_label(const Grid &g, int b) {
  std::string s = "block " + std::to_string(b);
  if (!g.blocks[b].name.empty()) s += " ('" + g.blocks[b].name + "')";
  return s;
}

std::string index_text(const Index &v, int dim) {
  std::string s = "(" + std::to_string(v[0]) + "," + std::to_string(v[1]);
  if (dim == 3) s += "," + std::to_string(v[2]);
  return s + ")";
}

// The face nodes of side s of cell c (block-local cell index), as node indices.
std::vector<Index> side_node_indices(const Index &c, int s, int dim) {
  const int a = s / 2;
  const auto t = tangential(a);
  std::vector<Index> out;
  for (int o1 = 0; o1 < (dim == 3 ? 2 : 1); ++o1)
    for (int o0 = 0; o0 < 2; ++o0) {
      Index v = c;
      v[a] += s & 1;
      v[t[0]] += o0;
      if (dim == 3) v[t[1]] += o1;
      out.push_back(v);
    }
  return out;
}

struct Key {
  int kind = -2; // BoundaryKind, or −1: interface
  int donor = -1;
  Index T{0, 0, 0}, off{0, 0, 0};
  bool operator==(const Key &o) const { return kind == o.kind && donor == o.donor && T == o.T && off == o.off; }
};

Index apply(const Index &T, const Index &v, int dim) {
  Index r{0, 0, 0};
  for (int m = 0; m < dim; ++m) r[std::abs(T[m]) - 1] += (T[m] > 0 ? 1 : -1) * v[m];
  return r;
}

} // namespace

std::array<int, 3> donor_node(const OneToOne &c, const std::array<int, 3> &v, int dim) {
  Index d{v[0] - c.range.begin[0], v[1] - c.range.begin[1], v[2] - c.range.begin[2]};
  d = apply(c.transform, d, dim);
  for (int m = 0; m < 3; ++m) d[m] += c.donor_range.begin[m];
  return d;
}

BlockSide range_side(const Block &block, const NodeRange &r, int dim, const std::string &what) {
  const Index n = node_counts(block);
  int side = -1, constant = 0;
  for (int m = 0; m < dim; ++m) {
    if (std::min(r.begin[m], r.end[m]) < 0 || std::max(r.begin[m], r.end[m]) >= n[m])
      throw std::runtime_error(what + ": the range leaves the block (index " + std::to_string(m) + " runs " +
                               std::to_string(r.begin[m]) + ".." + std::to_string(r.end[m]) + " of 0.." +
                               std::to_string(n[m] - 1) + ", 0-based)");
    if (r.begin[m] != r.end[m]) continue;
    ++constant;
    if (r.begin[m] == 0) side = 2 * m;
    else if (r.begin[m] == n[m] - 1) side = 2 * m + 1;
  }
  if (constant != 1 || side < 0)
    throw std::runtime_error(what + ": the range is not a rectangle of faces on one block side");
  return BlockSide(side);
}

BlockFaces block_faces(const Grid &grid, const Connectivity &conn) {
  const int dim = grid.dim, nsides = 2 * dim;
  const std::vector<double> X = gather_coordinates(grid);
  // keys[b][s]: the faces of side s of block b, t0 fastest
  std::vector<std::vector<std::vector<Key>>> keys(grid.blocks.size());
  for (std::size_t b = 0; b < grid.blocks.size(); ++b) {
    const Index nc = cell_counts(grid.blocks[b]);
    keys[b].resize(nsides);
    for (int s = 0; s < nsides; ++s) {
      const auto t = tangential(s / 2);
      keys[b][s].resize(std::size_t(nc[t[0]]) * (dim == 3 ? nc[t[1]] : 1));
    }
  }
  auto key_slot = [&](const CellIndex &ci, int s) -> Key & {
    const Index c{ci.i, ci.j, std::max(ci.k, 0)};
    const Index nc = cell_counts(grid.blocks[ci.block]);
    const auto t = tangential(s / 2);
    return keys[ci.block][s][std::size_t(c[t[0]]) + std::size_t(nc[t[0]]) * (dim == 3 ? c[t[1]] : 0)];
  };
  auto at_side = [&](const CellIndex &ci, int s) {
    const Index c{ci.i, ci.j, std::max(ci.k, 0)}, nc = cell_counts(grid.blocks[ci.block]);
    return (s & 1) ? c[s / 2] == nc[s / 2] - 1 : c[s / 2] == 0;
  };
  auto centroid = [&](const CellIndex &ci, int s) {
    std::array<double, 3> m{0, 0, 0};
    const auto nodes = side_node_indices({ci.i, ci.j, std::max(ci.k, 0)}, s, dim);
    for (const Index &v : nodes) {
      const std::size_t g = global_node(conn, grid, ci.block, v);
      for (int d = 0; d < 3; ++d) m[d] += X[3 * g + d] / double(nodes.size());
    }
    return m;
  };
  auto distance = [](const std::array<double, 3> &p, const double *q) {
    return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
  };
  // key of receiver face (side s of cell r) whose neighbour is side s2 of cell d
  auto interface_key = [&](const CellIndex &r, int s, const CellIndex &d, int s2) {
    const int a = s / 2, a2 = s2 / 2;
    const auto t = tangential(a);
    const auto donor_nodes = side_node_indices({d.i, d.j, std::max(d.k, 0)}, s2, dim);
    auto donor_of = [&](const Index &v) {
      const std::size_t g = global_node(conn, grid, r.block, v);
      const std::array<double, 3> p{X[3 * g], X[3 * g + 1], X[3 * g + 2]};
      Index best = donor_nodes[0];
      double dbest = 1e300;
      for (const Index &w : donor_nodes) {
        const double dist = distance(p, &X[3 * global_node(conn, grid, d.block, w)]);
        if (dist < dbest) dbest = dist, best = w;
      }
      return best;
    };
    Key k;
    k.kind = -1;
    k.donor = d.block;
    Index o{r.i, r.j, std::max(r.k, 0)};
    o[a] += s & 1;
    const Index d0 = donor_of(o);
    for (int q = 0; q < dim - 1; ++q) {
      Index v = o;
      v[t[q]] += 1;
      const Index dv = donor_of(v);
      int axis = -1, sign = 0;
      for (int m = 0; m < dim; ++m)
        if (dv[m] != d0[m]) axis = m, sign = dv[m] - d0[m];
      k.T[t[q]] = (axis + 1) * sign;
    }
    // out of the receiver across side s is into the donor across side s2
    k.T[a] = (a2 + 1) * ((s & 1) ? 1 : -1) * ((s2 & 1) ? -1 : 1);
    const Index To = apply(k.T, o, dim);
    for (int m = 0; m < 3; ++m) k.off[m] = d0[m] - To[m];
    return k;
  };

  for (std::size_t f = 0; f < conn.faces.size(); ++f) {
    const Face &face = conn.faces[f];
    const CellIndex L = conn.cell_index[face.cell[1]];
    const Block &bl = grid.blocks[L.block];
    // the side of L: the index all its face nodes share
    Index v[4];
    for (int q = 0; q < conn.face_nodes(); ++q) v[q] = node_ijk(bl, face.node[q] - conn.block_node_offset[L.block]);
    int sL = -1;
    for (int m = 0; m < dim && sL < 0; ++m) {
      bool same = true;
      for (int q = 1; q < conn.face_nodes(); ++q) same = same && v[q][m] == v[0][m];
      const Index c{L.i, L.j, std::max(L.k, 0)};
      if (same) sL = 2 * m + (v[0][m] == c[m] + 1 ? 1 : 0);
    }
    if (sL < 0 || !at_side(L, sL)) continue; // a face inside a block
    if (face.cell[2] == kNoCell) {
      key_slot(L, sL).kind = face.boundary;
      continue;
    }
    const CellIndex R = conn.cell_index[face.cell[2]];
    const auto cL = centroid(L, sL);
    int sR = -1;
    double best = 1e300;
    for (int s = 0; s < nsides; ++s) {
      if (!at_side(R, s) || (face.cell[2] == face.cell[1] && s == sL)) continue;
      const auto cR = centroid(R, s);
      const double dist = distance(cL, cR.data());
      if (dist < best) best = dist, sR = s;
    }
    key_slot(L, sL) = interface_key(L, sL, R, sR);
    key_slot(R, sR) = interface_key(R, sR, L, sL);
  }

  BlockFaces out;
  for (std::size_t b = 0; b < grid.blocks.size(); ++b) {
    const Block &blk = grid.blocks[b];
    const Index nc = cell_counts(blk), nn = node_counts(blk);
    for (int s = 0; s < nsides; ++s) {
      const int a = s / 2;
      const auto t = tangential(a);
      const int n0 = nc[t[0]], n1 = dim == 3 ? nc[t[1]] : 1;
      std::vector<Key> &k = keys[b][s];
      std::vector<char> done(k.size(), 0);
      for (int f1 = 0; f1 < n1; ++f1)
        for (int f0 = 0; f0 < n0; ++f0) {
          const std::size_t first = std::size_t(f0) + std::size_t(n0) * f1;
          if (done[first]) continue;
          const Key key = k[first];
          if (key.kind == -2)
            throw std::runtime_error("block_faces: face " + std::to_string(f0) + "," + std::to_string(f1) + " of side " +
                                     block_side_name(BlockSide(s)) + " of " + block_label(grid, int(b)) +
                                     " is in no face of the connectivity");
          int w = 1, h = 1;
          while (f0 + w < n0 && !done[first + w] && k[first + w] == key) ++w;
          for (bool grow = true; grow && f1 + h < n1;) {
            for (int q = 0; q < w && grow; ++q) {
              const std::size_t at = std::size_t(f0 + q) + std::size_t(n0) * (f1 + h);
              grow = !done[at] && k[at] == key;
            }
            if (grow) ++h;
          }
          for (int p = 0; p < h; ++p)
            for (int q = 0; q < w; ++q) done[std::size_t(f0 + q) + std::size_t(n0) * (f1 + p)] = 1;
          NodeRange r;
          r.begin[a] = r.end[a] = (s & 1) ? nn[a] - 1 : 0;
          r.begin[t[0]] = f0;
          r.end[t[0]] = f0 + w;
          if (dim == 3) {
            r.begin[t[1]] = f1;
            r.end[t[1]] = f1 + h;
          }
          if (key.kind >= 0) {
            out.boundaries.push_back({int(b), BlockSide(s), r, BoundaryKind(key.kind)});
            continue;
          }
          OneToOne c;
          c.block = int(b);
          c.donor = key.donor;
          c.side = BlockSide(s);
          c.range = r;
          c.transform = key.T;
          if (dim == 2) c.transform[2] = 0;
          for (const auto *p : {&r.begin, &r.end}) {
            const Index d = apply(key.T, *p, dim);
            Index &dst = p == &r.begin ? c.donor_range.begin : c.donor_range.end;
            for (int m = 0; m < 3; ++m) dst[m] = d[m] + key.off[m];
          }
          out.interfaces.push_back(c);
        }
    }
  }
  return out;
}

void check_interfaces(const Grid &grid, const Connectivity &conn, const std::vector<OneToOne> &interfaces) {
  const int dim = grid.dim;
  std::unordered_set<std::uint64_t> pairs;
  pairs.reserve(2 * conn.interior_faces);
  auto pair_key = [](int a, int b) { return (std::uint64_t(std::min(a, b)) << 32) | std::uint64_t(std::max(a, b)); };
  for (std::size_t f = 0; f < conn.interior_faces; ++f) pairs.insert(pair_key(conn.faces[f].cell[1], conn.faces[f].cell[2]));
  for (const OneToOne &c : interfaces) {
    const Block &rb = grid.blocks[c.block], &db = grid.blocks[c.donor];
    const std::string what = "1-to-1 interface of " + block_label(grid, c.block) + " (side " +
                             block_side_name(c.side) + ") with " + block_label(grid, c.donor);
    const int s = int(c.side), a = s / 2;
    const auto t = tangential(a);
    const int a2 = std::abs(c.transform[a]) - 1;
    const Index rn = cell_counts(rb), dn = node_counts(db), dc = cell_counts(db);
    Index lo, hi;
    for (int m = 0; m < 3; ++m) lo[m] = std::min(c.range.begin[m], c.range.end[m]), hi[m] = std::max(c.range.begin[m], c.range.end[m]);
    for (int f1 = lo[t[1]]; f1 < (dim == 3 ? hi[t[1]] : lo[t[1]] + 1); ++f1)
      for (int f0 = lo[t[0]]; f0 < hi[t[0]]; ++f0) {
        Index cell{0, 0, 0}, vlo{0, 0, 0}, vhi{0, 0, 0};
        cell[a] = (s & 1) ? rn[a] - 1 : 0;
        vlo[a] = vhi[a] = (s & 1) ? rn[a] : 0;
        cell[t[0]] = vlo[t[0]] = f0;
        vhi[t[0]] = f0 + 1;
        if (dim == 3) {
          cell[t[1]] = vlo[t[1]] = f1;
          vhi[t[1]] = f1 + 1;
        }
        const Index dlo = donor_node(c, vlo, dim), dhi = donor_node(c, vhi, dim);
        Index dcell{0, 0, 0};
        for (int m = 0; m < dim; ++m) {
          if (std::min(dlo[m], dhi[m]) < 0 || std::max(dlo[m], dhi[m]) >= dn[m])
            throw std::runtime_error(what + ": face " + index_text(cell, dim) + " maps to donor nodes " +
                                     index_text(dlo, dim) + ".." + index_text(dhi, dim) + " outside the donor block");
          dcell[m] = std::min(dlo[m], dhi[m]);
        }
        if (dlo[a2] != 0 && dlo[a2] != dn[a2] - 1)
          throw std::runtime_error(what + ": the donor face of face " + index_text(cell, dim) +
                                   " is not on a side of the donor block");
        dcell[a2] = dlo[a2] == 0 ? 0 : dc[a2] - 1;
        const int rc = global_cell(conn, rb, c.block, cell), donor_cell = global_cell(conn, db, c.donor, dcell);
        if (!pairs.count(pair_key(rc, donor_cell)))
          throw std::runtime_error(what + ": face " + index_text(cell, dim) + " (cells, 0-based) and donor cell " +
                                   index_text(dcell, dim) +
                                   " are not neighbours in the grid's connectivity (their nodes do not coincide, or a "
                                   "boundary condition covers the face)");
      }
  }
}

std::size_t snap_interfaces(Grid &grid, const std::vector<OneToOne> &interfaces) {
  const int dim = grid.dim;
  std::vector<std::size_t> offset(grid.blocks.size() + 1, 0);
  for (std::size_t b = 0; b < grid.blocks.size(); ++b) offset[b + 1] = offset[b] + grid.blocks[b].node_count();
  std::vector<std::size_t> parent(offset.back());
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  auto find = [&](std::size_t n) {
    while (parent[n] != n) n = parent[n] = parent[parent[n]];
    return n;
  };
  auto coord = [&](int b, std::size_t n, int d) {
    const Block &blk = grid.blocks[b];
    return d == 0 ? blk.x[n] : d == 1 ? blk.y[n] : blk.z[n];
  };
  for (const OneToOne &c : interfaces) {
    const Block &rb = grid.blocks[c.block], &db = grid.blocks[c.donor];
    const Index rn = node_counts(rb), dn = node_counts(db);
    Index lo, hi;
    for (int m = 0; m < 3; ++m) lo[m] = std::min(c.range.begin[m], c.range.end[m]), hi[m] = std::max(c.range.begin[m], c.range.end[m]);
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const Index v{i, j, k}, d = donor_node(c, v, dim);
          for (int m = 0; m < dim; ++m)
            if (d[m] < 0 || d[m] >= dn[m])
              throw std::runtime_error("1-to-1 interface of " + block_label(grid, c.block) + " with " +
                                       block_label(grid, c.donor) + ": node " + index_text(v, dim) +
                                       " maps to donor node " + index_text(d, dim) + " outside the donor block");
          const std::size_t nr = rb.node(i, j, k), nd = db.node(d[0], d[1], d[2]);
          // the shortest grid edge at the receiver node
          double h = 1e300, gap2 = 0.0;
          for (int m = 0; m < dim; ++m)
            for (int step : {-1, 1}) {
              Index w = v;
              w[m] += step;
              if (w[m] < 0 || w[m] >= rn[m]) continue;
              double e2 = 0.0;
              for (int dd = 0; dd < 3; ++dd) e2 += std::pow(coord(c.block, rb.node(w[0], w[1], w[2]), dd) - coord(c.block, nr, dd), 2);
              h = std::min(h, std::sqrt(e2));
            }
          for (int dd = 0; dd < 3; ++dd) gap2 += std::pow(coord(c.block, nr, dd) - coord(c.donor, nd, dd), 2);
          if (std::sqrt(gap2) > 0.01 * h)
            throw std::runtime_error("1-to-1 interface of " + block_label(grid, c.block) + " with " +
                                     block_label(grid, c.donor) + ": node " + index_text(v, dim) + " and donor node " +
                                     index_text(d, dim) + " are " + std::to_string(std::sqrt(gap2)) +
                                     " apart, more than 1 % of the grid spacing there (" + std::to_string(h) + ")");
          const std::size_t ra = find(offset[c.block] + nr), rd = find(offset[c.donor] + nd);
          if (ra != rd) parent[std::max(ra, rd)] = std::min(ra, rd);
        }
  }
  std::size_t moved = 0;
  for (std::size_t b = 0; b < grid.blocks.size(); ++b)
    for (std::size_t n = 0; n < grid.blocks[b].node_count(); ++n) {
      const std::size_t root = find(offset[b] + n);
      if (root == offset[b] + n) continue;
      const std::size_t rb = std::upper_bound(offset.begin(), offset.end(), root) - offset.begin() - 1;
      const std::size_t rn = root - offset[rb];
      Block &blk = grid.blocks[b];
      const double x = grid.blocks[rb].x[rn], y = grid.blocks[rb].y[rn], z = grid.blocks[rb].z[rn];
      if (blk.x[n] != x || blk.y[n] != y || blk.z[n] != z) ++moved;
      blk.x[n] = x;
      blk.y[n] = y;
      blk.z[n] = z;
    }
  return moved;
}

} // namespace sdeu
