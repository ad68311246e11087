#include "mesh/motion_modes.hpp"

#include "mesh/kd_tree.hpp"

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
  try {
    m.shape = SurfaceInterpolant(m.points, m.displacements);
  } catch (const std::exception &e) {
    throw std::runtime_error("mode file '" + m.file + "': " + e.what());
  }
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

MotionMode parse_mode(const std::string &name, const ReferenceGeometry &ref, double pitch_axis, double flap_hinge) {
  MotionMode m = parse_mode(name, ref.station(pitch_axis), ref.station(flap_hinge));
  m.pitch_axis_up = ref.z_le;
  m.plunge_scale = ref.chord;
  return m;
}

void mode_displacement(const MotionMode &m, int dim, const double *p, double *d) {
  const int up = dim == 2 ? 1 : 2;
  d[0] = d[1] = d[2] = 0.0;
  switch (m.kind) {
  case ModeKind::Pitch:
    d[0] = p[up] - m.pitch_axis_up;
    d[up] = -(p[0] - m.pitch_axis);
    break;
  case ModeKind::Plunge: d[up] = m.plunge_scale; break;
  case ModeKind::Flap:
    if (p[0] > m.flap_hinge) d[up] = -(p[0] - m.flap_hinge);
    break;
  case ModeKind::File:
    m.shape.evaluate(p, d);
    if (dim == 2) d[2] = 0.0;
    break;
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
  // Franke–Little blend of the k nearest wall nodes' displacements, faded to
  // zero at the decay radius; the weights are shared by all modes
  std::vector<double> wxyz(3 * wn.size());
  for (std::size_t k = 0; k < wn.size(); ++k)
    for (int c = 0; c < 3; ++c) wxyz[3 * k + c] = X[3 * wn[k] + c];
  const KdTree tree(wxyz);
  const int kq = int(std::min<std::size_t>(kBlendNeighbours + 1, wn.size()));
  std::vector<std::pair<double, int>> near;
  std::vector<int> hint; // the previous query's neighbours: nodes come along grid lines, neighbour after neighbour
  std::vector<double> acc(3 * nm);
  for (std::size_t n = 0; n < conn.nodes; ++n) {
    if (is_wall[n] || tree.distance2_to_bounds(&X[3 * n]) >= opt.decay_radius * opt.decay_radius) continue;
    tree.nearest(&X[3 * n], kq, hint, &near);
    hint.clear();
    for (const auto &e : near) hint.push_back(e.second);
    const double d0 = std::sqrt(near[0].first);
    const double s = std::min(1.0, d0 / opt.decay_radius);
    const double phi = 1.0 - 3.0 * s * s + 2.0 * s * s * s;
    if (phi == 0.0) continue;
    if (d0 == 0.0) { // on the wall of another block (a duplicate node of an interface)
      for (std::size_t e = 0; e < 3 * nm; ++e) dX[e / 3][3 * n + e % 3] = wd[3 * nm * near[0].second + e];
      continue;
    }
    // R: the (k+1)-th nearest; with no more than k wall nodes in all, any R
    // beyond the farthest that is continuous in p (twice the farthest)
    const bool all = int(wn.size()) <= kBlendNeighbours;
    const double R = all ? 2.0 * std::sqrt(near.back().first) : std::sqrt(near.back().first);
    const int used = all ? kq : kq - 1;
    // all k + 1 at the same distance (a centre of symmetry) leave every
    // weight zero: their limit there is the plain mean
    const bool tie = std::sqrt(near[0].first) >= R;
    double wsum = 0.0;
    std::fill(acc.begin(), acc.end(), 0.0);
    for (int i = 0; i < used; ++i) {
      const double r = std::sqrt(near[i].first), t = std::max(0.0, R - r) / (R * r), w = tie ? 1.0 : t * t;
      wsum += w;
      const double *src = &wd[3 * nm * near[i].second];
      for (std::size_t e = 0; e < 3 * nm; ++e) acc[e] += w * src[e];
    }
    for (std::size_t e = 0; e < 3 * nm; ++e) dX[e / 3][3 * n + e % 3] = phi * acc[e] / wsum;
  }
  return dX;
}

std::vector<double> grid_perturbation(const Connectivity &conn, const std::vector<double> &X, const MotionMode &m,
                                      const DeformationOptions &opt) {
  return grid_perturbations(conn, X, {m}, opt)[0];
}

} // namespace sdeu
