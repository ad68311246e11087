#include "mesh/motion_modes.hpp"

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

std::vector<double> grid_perturbation(const Connectivity &conn, const std::vector<double> &X, const MotionMode &m,
                                      const DeformationOptions &opt) {
  std::vector<double> dX(X.size(), 0.0);
  if (opt.kind == Deformation::Rigid) {
    if (m.kind != ModeKind::Pitch && m.kind != ModeKind::Plunge)
      throw std::runtime_error("mode '" + m.name + "' is not a rigid-body mode: use -lfd_deformation blend");
    for (std::size_t n = 0; n < conn.nodes; ++n) mode_displacement(m, conn.dim, &X[3 * n], &dX[3 * n]);
    return dX;
  }
  const std::vector<int> wn = wall_nodes(conn);
  if (wn.empty()) throw std::runtime_error("the grid has no wall: nothing to move");
  std::vector<double> wd(3 * wn.size());
  for (std::size_t k = 0; k < wn.size(); ++k) mode_displacement(m, conn.dim, &X[3 * wn[k]], &wd[3 * k]);
  std::vector<char> is_wall(conn.nodes, 0);
  for (std::size_t k = 0; k < wn.size(); ++k) {
    is_wall[wn[k]] = 1;
    for (int c = 0; c < 3; ++c) dX[3 * wn[k] + c] = wd[3 * k + c];
  }
  for (std::size_t n = 0; n < conn.nodes; ++n) {
    if (is_wall[n]) continue;
    double wsum = 0.0, acc[3] = {0, 0, 0}, dmin2 = 1e300;
    for (std::size_t k = 0; k < wn.size(); ++k) {
      double r2 = 0.0;
      for (int c = 0; c < 3; ++c) {
        const double d = X[3 * n + c] - X[3 * wn[k] + c];
        r2 += d * d;
      }
      dmin2 = std::min(dmin2, r2);
      const double w = 1.0 / (r2 * std::sqrt(r2));
      wsum += w;
      for (int c = 0; c < 3; ++c) acc[c] += w * wd[3 * k + c];
    }
    const double s = std::min(1.0, std::sqrt(dmin2) / opt.decay_radius);
    const double phi = 1.0 - 3.0 * s * s + 2.0 * s * s * s;
    for (int c = 0; c < 3; ++c) dX[3 * n + c] = phi * acc[c] / wsum;
  }
  return dX;
}

} // namespace sdeu
