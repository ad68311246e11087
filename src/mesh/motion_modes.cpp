#include "mesh/motion_modes.hpp"

#include "simd/simd.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sdeu {

namespace {

MotionMode read_mode_file(MotionMode m) {
  std::ifstream in(m.file);
  if (!in) throw std::runtime_error("cannot read mode file '" + m.file + "'");
  std::string line;
  int lineno = 0, columns = -1;
  while (std::getline(in, line)) {
    ++lineno;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> v;
    double x;
    while (ss >> x) v.push_back(x);
    if (!ss.eof() || (v.size() != 4 && v.size() != 6))
      throw std::runtime_error("mode file '" + m.file + "' line " + std::to_string(lineno) +
                               ": expected 'x y dx dy' or 'x y z dx dy dz'");
    if (columns >= 0 && int(v.size()) != columns)
      throw std::runtime_error("mode file '" + m.file + "' line " + std::to_string(lineno) + ": column count changes");
    columns = int(v.size());
    for (double y : v)
      if (!std::isfinite(y)) throw std::runtime_error("mode file '" + m.file + "' line " + std::to_string(lineno) + ": not finite");
    const int nd = columns / 2;
    for (int d = 0; d < 3; ++d) m.points.push_back(d < nd ? v[d] : 0.0);
    for (int d = 0; d < 3; ++d) m.displacements.push_back(d < nd ? v[nd + d] : 0.0);
  }
  if (m.points.empty()) throw std::runtime_error("mode file '" + m.file + "' has no points");
  return m;
}

} // namespace

MotionMode parse_mode(const std::string &name, double pitch_axis, double flap_hinge) {
  MotionMode m;
  m.name = name;
  m.pitch_axis = pitch_axis;
  m.flap_hinge = flap_hinge;
  if (name == "pitch") m.kind = ModeKind::Pitch;
  else if (name == "plunge") m.kind = ModeKind::Plunge;
  else if (name == "flap") m.kind = ModeKind::Flap;
  else if (name.rfind("file:", 0) == 0) {
    m.kind = ModeKind::File;
    m.file = name.substr(5);
    return read_mode_file(m);
  } else
    throw std::runtime_error("unknown motion mode '" + name + "' (pitch, plunge, flap, file:PATH)");
  return m;
}

void mode_displacement(const MotionMode &m, int dim, const double *p, double *d) {
  const int up = dim == 2 ? 1 : 2;
  d[0] = d[1] = d[2] = 0.0;
  switch (m.kind) {
  case ModeKind::Pitch:
    d[0] = p[up];
    d[up] = -(p[0] - m.pitch_axis);
    break;
  case ModeKind::Plunge: d[up] = 1.0; break;
  case ModeKind::Flap:
    if (p[0] > m.flap_hinge) d[up] = -(p[0] - m.flap_hinge);
    break;
  case ModeKind::File: {
    std::size_t best = 0;
    double bd = 1e300;
    for (std::size_t k = 0; k < m.points.size() / 3; ++k) {
      double r2 = 0.0;
      for (int c = 0; c < 3; ++c) r2 += std::pow(p[c] - m.points[3 * k + c], 2);
      if (r2 < bd) bd = r2, best = k;
    }
    for (int c = 0; c < 3; ++c) d[c] = m.displacements[3 * best + c];
    break;
  }
  }
}

std::vector<int> wall_nodes(const Connectivity &conn) {
  std::vector<char> on(conn.nodes, 0);
  for (std::size_t f = conn.interior_faces; f < conn.faces.size(); ++f)
    if (conn.faces[f].boundary == int(BoundaryKind::Wall))
      for (int a = 0; a < conn.face_nodes(); ++a) on[conn.faces[f].node[a]] = 1;
  std::vector<int> out;
  for (std::size_t n = 0; n < conn.nodes; ++n)
    if (on[n]) out.push_back(int(n));
  return out;
}

namespace {

using simd::v4d;

// w_k = 1/r_k³ from the point (x, y, z) to every wall node; returns Σ w_k and
// the least r_k² (four wall nodes per vector operation)
SDEU_MULTIVERSION double blend_weights(double x, double y, double z, const double *wx, const double *wy,
                                       const double *wz, std::size_t nw, double *w, double *dmin2) {
  v4d acc = {0.0, 0.0, 0.0, 0.0}, mn = {1e300, 1e300, 1e300, 1e300};
  std::size_t k = 0;
  for (; k + 4 <= nw; k += 4) {
    const v4d dx = x - simd::load4(wx + k), dy = y - simd::load4(wy + k), dz = z - simd::load4(wz + k);
    const v4d r2 = dx * dx + dy * dy + dz * dz;
    mn = r2 < mn ? r2 : mn;
    v4d r;
    for (int l = 0; l < 4; ++l) r[l] = std::sqrt(r2[l]);
    const v4d wk = 1.0 / (r2 * r);
    simd::store4(w + k, wk);
    acc += wk;
  }
  double sum = simd::sum(acc), m = std::min(std::min(mn[0], mn[1]), std::min(mn[2], mn[3]));
  for (; k < nw; ++k) {
    const double dx = x - wx[k], dy = y - wy[k], dz = z - wz[k], r2 = dx * dx + dy * dy + dz * dz;
    m = std::min(m, r2);
    w[k] = 1.0 / (r2 * std::sqrt(r2));
    sum += w[k];
  }
  *dmin2 = m;
  return sum;
}

SDEU_MULTIVERSION double dot(const double *a, const double *b, std::size_t n) {
  v4d acc = {0.0, 0.0, 0.0, 0.0};
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) acc += simd::load4(a + k) * simd::load4(b + k);
  double s = simd::sum(acc);
  for (; k < n; ++k) s += a[k] * b[k];
  return s;
}

} // namespace

std::vector<std::vector<double>> grid_perturbations(const Connectivity &conn, const std::vector<double> &X,
                                                   const std::vector<MotionMode> &modes, const DeformationOptions &opt) {
  const std::size_t nm = modes.size();
  std::vector<std::vector<double>> dX(nm, std::vector<double>(X.size(), 0.0));
  if (opt.kind == Deformation::Rigid) {
    for (std::size_t j = 0; j < nm; ++j) {
      const MotionMode &m = modes[j];
      if (m.kind != ModeKind::Pitch && m.kind != ModeKind::Plunge)
        throw std::runtime_error("mode '" + m.name + "' is not a rigid-body mode: use -lfd_deformation blend");
      for (std::size_t n = 0; n < conn.nodes; ++n) mode_displacement(m, conn.dim, &X[3 * n], &dX[j][3 * n]);
    }
    return dX;
  }
  if (nm == 0) return dX;
  const std::vector<int> wn = wall_nodes(conn);
  if (wn.empty()) throw std::runtime_error("the grid has no wall: nothing to move");
  // wall displacements of every mode, [k][3·j + c]
  std::vector<double> wd(3 * nm * wn.size());
  for (std::size_t k = 0; k < wn.size(); ++k)
    for (std::size_t j = 0; j < nm; ++j) mode_displacement(modes[j], conn.dim, &X[3 * wn[k]], &wd[3 * (nm * k + j)]);
  std::vector<char> is_wall(conn.nodes, 0);
  for (std::size_t k = 0; k < wn.size(); ++k) {
    is_wall[wn[k]] = 1;
    for (std::size_t j = 0; j < nm; ++j)
      for (int c = 0; c < 3; ++c) dX[j][3 * wn[k] + c] = wd[3 * (nm * k + j) + c];
  }
  // inverse-distance (1/r³) blend of the wall displacements, faded to zero
  // at the decay radius; the weights are shared by all modes. The wall
  // nodes and their displacements are kept as separate arrays, so that the
  // weights of a node and their sums over the wall are vector loops.
  const std::size_t nw = wn.size(), ne = 3 * nm;
  std::vector<double> wx(nw), wy(nw), wz(nw), wdisp(ne * nw), w(nw);
  for (std::size_t k = 0; k < nw; ++k) {
    wx[k] = X[3 * wn[k]], wy[k] = X[3 * wn[k] + 1], wz[k] = X[3 * wn[k] + 2];
    for (std::size_t e = 0; e < ne; ++e) wdisp[e * nw + k] = wd[ne * k + e];
  }
  for (std::size_t n = 0; n < conn.nodes; ++n) {
    if (is_wall[n]) continue;
    const double x = X[3 * n], y = X[3 * n + 1], z = X[3 * n + 2];
    double dmin2;
    const double wsum = blend_weights(x, y, z, wx.data(), wy.data(), wz.data(), nw, w.data(), &dmin2);
    const double s = std::min(1.0, std::sqrt(dmin2) / opt.decay_radius);
    const double phi = 1.0 - 3.0 * s * s + 2.0 * s * s * s;
    for (std::size_t e = 0; e < ne; ++e) dX[e / 3][3 * n + e % 3] = phi * dot(w.data(), &wdisp[e * nw], nw) / wsum;
  }
  return dX;
}

std::vector<double> grid_perturbation(const Connectivity &conn, const std::vector<double> &X, const MotionMode &m,
                                      const DeformationOptions &opt) {
  return grid_perturbations(conn, X, {m}, opt)[0];
}

} // namespace sdeu
