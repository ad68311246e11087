// Cell-quality measures and validity check (definitions in grid_quality.hpp):
// shoelace areas / trilinear-hexahedron volumes (2x2x2 Gauss, exact for the
// trilinear map), equiangle skewness of corner angles, edge aspect ratio, and
// the corner-Jacobian test for inverted, non-convex and bow-tie cells.
#include "mesh/grid_quality.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace sdeu {

namespace {

struct V3 {
  double x, y, z;
};
V3 operator-(const V3 &a, const V3 &b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator+(const V3 &a, const V3 &b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator*(double s, const V3 &a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(const V3 &a, const V3 &b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(const V3 &a, const V3 &b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double norm(const V3 &a) { return std::sqrt(dot(a, a)); }

// Corner c = a + 2b + 4c of the cell, (a,b,c) in {0,1}^3 offsets in (i,j,k);
// 2D cells use only the first four.
struct Cell {
  std::array<V3, 8> p;
};

Cell gather(const Block &b, int dim, int i, int j, int k) {
  Cell c;
  const int nc = dim == 3 ? 8 : 4;
  for (int n = 0; n < nc; ++n) {
    const std::size_t id = b.node(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1));
    c.p[n] = {b.x[id], b.y[id], dim == 3 ? b.z[id] : 0.0};
  }
  return c;
}

// Counter-clockwise order of the 2D corners: (0,0),(1,0),(1,1),(0,1).
constexpr int kQuad[4] = {0, 1, 3, 2};
// The six faces of a hexahedron as corner cycles.
constexpr int kFaces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                              {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
// The twelve hexahedron edges.
constexpr int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                               {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

double area2d(const Cell &c) {
  const V3 &a = c.p[0], &b = c.p[1], &d = c.p[3], &e = c.p[2]; // ccw a b d e
  return 0.5 * ((d.x - a.x) * (e.y - b.y) - (e.x - b.x) * (d.y - a.y));
}

// Jacobian determinant of the trilinear map at reference point (u,v,w).
double trilinear_det(const Cell &c, double u, double v, double w) {
  const double s[2] = {1.0 - u, u}, t[2] = {1.0 - v, v}, r[2] = {1.0 - w, w};
  V3 du{0, 0, 0}, dv{0, 0, 0}, dw{0, 0, 0};
  for (int b = 0; b < 2; ++b)
    for (int a = 0; a < 2; ++a) {
      du = du + (t[a] * r[b]) * (c.p[1 + 2 * a + 4 * b] - c.p[2 * a + 4 * b]);
      dv = dv + (s[a] * r[b]) * (c.p[a + 2 + 4 * b] - c.p[a + 4 * b]);
      dw = dw + (s[a] * t[b]) * (c.p[a + 2 * b + 4] - c.p[a + 2 * b]);
    }
  return dot(du, cross(dv, dw));
}

double volume3d(const Cell &c) {
  const double g0 = 0.5 - 0.5 / std::sqrt(3.0), g1 = 0.5 + 0.5 / std::sqrt(3.0);
  const double g[2] = {g0, g1};
  double v = 0.0;
  for (double w : g)
    for (double t : g)
      for (double u : g) v += trilinear_det(c, u, t, w);
  return 0.125 * v;
}

double volume(const Cell &c, int dim) { return dim == 3 ? volume3d(c) : area2d(c); }

// Corner angle in degrees between edges to the previous and next corner.
double corner_angle(const V3 &prev, const V3 &at, const V3 &next) {
  const V3 a = prev - at, b = next - at;
  return std::atan2(norm(cross(a, b)), dot(a, b)) * (180.0 / 3.14159265358979323846);
}

double skewness(const Cell &c, int dim) {
  double tmin = 180.0, tmax = 0.0;
  auto face = [&](const int *cyc) {
    for (int n = 0; n < 4; ++n) {
      const double t = corner_angle(c.p[cyc[(n + 3) % 4]], c.p[cyc[n]], c.p[cyc[(n + 1) % 4]]);
      tmin = std::min(tmin, t);
      tmax = std::max(tmax, t);
    }
  };
  if (dim == 3)
    for (const auto &f : kFaces) face(f);
  else
    face(kQuad);
  return std::max((tmax - 90.0) / 90.0, (90.0 - tmin) / 90.0);
}

double aspect_ratio(const Cell &c, int dim) {
  double lmin = std::numeric_limits<double>::infinity(), lmax = 0.0;
  const int ne = dim == 3 ? 12 : 0;
  auto edge = [&](int a, int b) {
    const double l = norm(c.p[a] - c.p[b]);
    lmin = std::min(lmin, l);
    lmax = std::max(lmax, l);
  };
  if (dim == 3)
    for (int e = 0; e < ne; ++e) edge(kEdges[e][0], kEdges[e][1]);
  else
    for (int n = 0; n < 4; ++n) edge(kQuad[n], kQuad[(n + 1) % 4]);
  if (lmin == 0.0) return std::numeric_limits<double>::infinity();
  return lmax / lmin;
}

std::string block_label(const Grid &g, int b) {
  std::ostringstream os;
  os << "block " << b << " '" << g.blocks[b].name << "'";
  return os.str();
}

std::string cell_label(int dim, int i, int j, int k) {
  std::ostringstream os;
  os << "(" << i << "," << j;
  if (dim == 3) os << "," << k;
  os << ")";
  return os.str();
}

// Relative corner Jacobian accepted as a flat corner: round-off of an exactly
// straight angle (|sin θ| of about 1e-16 per operation).
constexpr double kFlatCorner = 1e-10;

// the message in user terms (make_grid adds the grid file's name)
[[noreturn]] void fail(const std::string &msg) { throw std::runtime_error("invalid grid: " + msg); }

void check_structure(const Grid &g) {
  if (g.dim != 2 && g.dim != 3) fail("grid dim = " + std::to_string(g.dim) + ", must be 2 or 3");
  for (int b = 0; b < int(g.blocks.size()); ++b) {
    const Block &bl = g.blocks[b];
    std::ostringstream os;
    os << block_label(g, b) << ": ";
    if (bl.ni < 1 || bl.nj < 1 || (g.dim == 3 && bl.nk < 1) || (g.dim == 2 && bl.nk != 0)) {
      os << "bad cell counts ni=" << bl.ni << " nj=" << bl.nj << " nk=" << bl.nk << " for a "
         << g.dim << "D grid (need ni, nj >= 1 and nk " << (g.dim == 2 ? "== 0)" : ">= 1)");
      fail(os.str());
    }
    const std::size_t n = bl.node_count();
    const std::size_t sz[3] = {bl.x.size(), bl.y.size(), bl.z.size()};
    for (int c = 0; c < 3; ++c)
      if (sz[c] != n) {
        os << "coordinate array " << "xyz"[c] << " has " << sz[c] << " entries, node_count() is " << n
           << " (" << bl.ni + 1 << "x" << bl.nj + 1 << "x" << bl.nk + 1 << " nodes)";
        fail(os.str());
      }
  }
}

} // namespace

double cell_volume(const Block &b, int dim, int i, int j, int k) { return volume(gather(b, dim, i, j, k), dim); }
double cell_skewness(const Block &b, int dim, int i, int j, int k) { return skewness(gather(b, dim, i, j, k), dim); }
double cell_aspect_ratio(const Block &b, int dim, int i, int j, int k) {
  return aspect_ratio(gather(b, dim, i, j, k), dim);
}

GridQuality assess_grid(const Grid &g) {
  check_structure(g);
  GridQuality q;
  q.dim = g.dim;
  q.min_volume = std::numeric_limits<double>::infinity();
  q.max_volume = -std::numeric_limits<double>::infinity();
  double skew_sum = 0.0;
  for (int b = 0; b < int(g.blocks.size()); ++b) {
    const Block &bl = g.blocks[b];
    const int nk = g.dim == 3 ? bl.nk : 1;
    for (int k = 0; k < nk; ++k)
      for (int j = 0; j < bl.nj; ++j)
        for (int i = 0; i < bl.ni; ++i) {
          const Cell c = gather(bl, g.dim, i, j, k);
          const double v = volume(c, g.dim), s = skewness(c, g.dim), a = aspect_ratio(c, g.dim);
          const CellIndex at{b, i, j, k};
          ++q.cells;
          q.total_volume += v;
          skew_sum += s;
          if (!(v > 0.0)) ++q.nonpositive_cells;
          if (v < q.min_volume) { q.min_volume = v; q.min_volume_cell = at; }
          if (v > q.max_volume) { q.max_volume = v; q.max_volume_cell = at; }
          if (s > q.max_skewness || q.max_skewness_cell.block < 0) { q.max_skewness = s; q.max_skewness_cell = at; }
          if (a > q.max_aspect_ratio || q.max_aspect_ratio_cell.block < 0) {
            q.max_aspect_ratio = a;
            q.max_aspect_ratio_cell = at;
          }
        }
  }
  if (q.cells == 0) {
    q.min_volume = q.max_volume = 0.0;
    return q;
  }
  q.mean_skewness = skew_sum / double(q.cells);
  q.worst_block = q.nonpositive_cells > 0 ? q.min_volume_cell.block : q.max_skewness_cell.block;
  return q;
}

void check_grid(const Grid &g) {
  check_structure(g);
  const char *vol = g.dim == 3 ? "volume" : "area";
  for (int b = 0; b < int(g.blocks.size()); ++b) {
    const Block &bl = g.blocks[b];
    for (std::size_t n = 0; n < bl.node_count(); ++n)
      if (!std::isfinite(bl.x[n]) || !std::isfinite(bl.y[n]) || (g.dim == 3 && !std::isfinite(bl.z[n]))) {
        const int i = int(n % bl.nodes_i()), j = int(n / bl.nodes_i() % bl.nodes_j());
        const int k = int(n / (std::size_t(bl.nodes_i()) * bl.nodes_j()));
        std::ostringstream os;
        os.precision(17);
        os << block_label(g, b) << " node " << cell_label(g.dim, i, j, k) << ": non-finite coordinate ("
           << bl.x[n] << ", " << bl.y[n] << ", " << bl.z[n] << ")";
        fail(os.str());
      }
    const int nk = g.dim == 3 ? bl.nk : 1;
    for (int k = 0; k < nk; ++k)
      for (int j = 0; j < bl.nj; ++j)
        for (int i = 0; i < bl.ni; ++i) {
          const Cell c = gather(bl, g.dim, i, j, k);
          const double v = volume(c, g.dim);
          if (!(v > 0.0)) {
            std::ostringstream os;
            os.precision(17);
            os << block_label(g, b) << " cell " << cell_label(g.dim, i, j, k) << ": " << (v == 0.0 ? "zero" : "negative")
               << " " << vol << " " << v << " (inverted or degenerate cell)";
            fail(os.str());
          }
          // Corner Jacobians: edges along +i, +j (+k) meeting at each corner.
          const int nc = g.dim == 3 ? 8 : 4;
          for (int n = 0; n < nc; ++n) {
            const int a = n & 1, bb = (n >> 1) & 1, cc = (n >> 2) & 1;
            const V3 di = c.p[1 + 2 * bb + 4 * cc] - c.p[2 * bb + 4 * cc];
            const V3 dj = c.p[a + 2 + 4 * cc] - c.p[a + 4 * cc];
            double jac, scale;
            if (g.dim == 3) {
              const V3 dk = c.p[a + 2 * bb + 4] - c.p[a + 2 * bb];
              jac = dot(di, cross(dj, dk));
              scale = norm(di) * norm(dj) * norm(dk);
            } else {
              jac = di.x * dj.y - di.y * dj.x;
              scale = norm(di) * norm(dj);
            }
            // a flat (180°) corner, zero to round-off, is valid: the leading
            // edge of a C-H tip sheet has one in each of its two cells
            if (!(jac > -kFlatCorner * scale) || !(scale > 0.0)) {
              std::ostringstream os;
              os.precision(17);
              os << block_label(g, b) << " cell " << cell_label(g.dim, i, j, k) << ": "
                 << (g.dim == 3 ? "self-intersecting or non-convex hexahedron: corner Jacobian "
                                : "self-intersecting (bow-tie) or non-convex quad: corner cross product ")
                 << jac << " <= 0 at node " << cell_label(g.dim, i + a, j + bb, k + cc) << " (" << vol << " " << v
                 << ")";
              fail(os.str());
            }
          }
        }
  }
}

std::string format_grid_quality(const GridQuality &q) {
  const char *vol = q.dim == 3 ? "volume" : "area";
  auto at = [&](const CellIndex &c) { return "block " + std::to_string(c.block) + " cell " + cell_label(q.dim, c.i, c.j, c.k); };
  std::ostringstream os;
  os.precision(6);
  os << q.cells << " cells; " << vol << " min " << q.min_volume << " (" << at(q.min_volume_cell) << ") max "
     << q.max_volume << "; skewness max " << q.max_skewness << " (" << at(q.max_skewness_cell) << ") mean "
     << q.mean_skewness << "; aspect ratio max " << q.max_aspect_ratio << " (" << at(q.max_aspect_ratio_cell) << ")";
  if (q.nonpositive_cells > 0) os << "; " << q.nonpositive_cells << " cells with " << vol << " <= 0";
  return os.str();
}

} // namespace sdeu
