#include "mesh/wing_section.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "mesh/geometry.hpp"

namespace sdeu {

SpanRange wall_span_range(const Connectivity &conn, const std::vector<double> &X,
                          const std::vector<std::size_t> &wall_faces) {
  if (conn.dim != 3) throw std::runtime_error("wing sections need a 3D grid");
  if (wall_faces.empty()) throw std::runtime_error("wing sections: the grid has no wall faces");
  SpanRange r{1e300, -1e300};
  for (std::size_t f : wall_faces)
    for (int a = 0; a < 4; ++a) {
      const double y = X[3 * conn.faces[f].node[a] + 1];
      r.root = std::min(r.root, y);
      r.tip = std::max(r.tip, y);
    }
  return r;
}

namespace {

std::string eta_text(double eta) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", eta);
  return buf;
}

// The local chord line from the cut points (see the header).
void chord_line(WingSection &s, const std::vector<std::array<double, 2>> &pts) {
  double xmax = -1e300;
  for (const auto &p : pts) xmax = std::max(xmax, p[0]);
  double span_x = 0.0;
  for (const auto &p : pts) span_x = std::max(span_x, xmax - p[0]);
  // points within round-off of the largest x form the trailing edge
  const double tol = 1e-12 * std::max(1.0, span_x);
  double tx = 0.0, tz = 0.0;
  int n = 0;
  for (const auto &p : pts)
    if (p[0] >= xmax - tol) tx += p[0], tz += p[1], ++n;
  s.x_te = tx / n;
  s.z_te = tz / n;
  double best = -1.0;
  for (const auto &p : pts) {
    const double d2 = std::pow(p[0] - s.x_te, 2) + std::pow(p[1] - s.z_te, 2);
    if (d2 > best) best = d2, s.x_le = p[0], s.z_le = p[1];
  }
  s.chord = std::sqrt(best);
  s.twist_deg = std::atan2(s.z_le - s.z_te, s.x_te - s.x_le) * 180.0 / M_PI;
}

} // namespace

WingSection cut_wing_section(const Connectivity &conn, const std::vector<double> &X,
                             const std::vector<std::size_t> &wall_faces, double eta) {
  if (!(eta >= 0.0 && eta <= 1.0))
    throw std::runtime_error("wing station eta = " + eta_text(eta) + " is not in [0, 1] (y/s)");
  const SpanRange r = wall_span_range(conn, X, wall_faces);
  WingSection s;
  s.eta = eta;
  s.y = eta == 1.0 ? r.tip : r.root + eta * (r.tip - r.root);
  const double y0 = s.y;
  // which side of the plane a node is on; ties outboard (inboard at the tip)
  auto outboard = [&](int n) { return eta == 1.0 ? X[3 * n + 1] >= y0 : X[3 * n + 1] > y0; };
  std::vector<std::array<double, 2>> pts;
  std::vector<Point<double>> area;
  for (std::size_t k = 0; k < wall_faces.size(); ++k) {
    const Face &f = conn.faces[wall_faces[k]];
    std::vector<EdgePoint> cut;
    for (int e = 0; e < 4; ++e) {
      const int a = f.node[e], b = f.node[(e + 1) % 4];
      if (outboard(a) == outboard(b)) continue;
      const double ya = X[3 * a + 1], yb = X[3 * b + 1];
      cut.push_back(EdgePoint{a, b, (y0 - ya) / (yb - ya)});
    }
    // two crossings, or four on a saddle-shaped face (taken in edge order)
    for (std::size_t c = 0; c + 1 < cut.size(); c += 2) {
      SectionSegment seg;
      seg.wall = k;
      seg.p0 = cut[c];
      seg.p1 = cut[c + 1];
      double p0[3], p1[3];
      edge_point(X.data(), seg.p0, p0);
      edge_point(X.data(), seg.p1, p1);
      const Point<double> S = face_area_vector(conn, f, X.data());
      const double nx = p1[2] - p0[2], nz = -(p1[0] - p0[0]);
      seg.sign = nx * S[0] + nz * S[2] < 0.0 ? -1.0 : 1.0;
      seg.upper = S[2] < 0.0;
      s.segments.push_back(seg);
      area.push_back(S);
      pts.push_back({p0[0], p0[2]});
      pts.push_back({p1[0], p1[2]});
    }
  }
  if (s.segments.empty())
    throw std::runtime_error("wing station eta = " + eta_text(eta) + " (y = " + eta_text(y0) +
                             ") cuts no wall face");
  chord_line(s, pts);
  if (!(s.chord > 0.0)) throw std::runtime_error("wing station eta = " + eta_text(eta) + ": the cut has zero chord");
  // vertical faces (a blunt base, a tip cap): side by position against the chord line
  for (std::size_t i = 0; i < s.segments.size(); ++i) {
    if (area[i][2] != 0.0) continue;
    double p0[3], p1[3];
    edge_point(X.data(), s.segments[i].p0, p0);
    edge_point(X.data(), s.segments[i].p1, p1);
    const double xm = 0.5 * (p0[0] + p1[0]), zm = 0.5 * (p0[2] + p1[2]);
    const double cross = (s.x_te - s.x_le) * (zm - s.z_le) - (s.z_te - s.z_le) * (xm - s.x_le);
    s.segments[i].upper = cross >= 0.0;
  }
  return s;
}

} // namespace sdeu
