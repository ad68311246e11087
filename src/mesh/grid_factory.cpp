#include "mesh/grid_factory.hpp"

#include <cctype>
#include <cmath>
#include <stdexcept>
#include <sys/stat.h>

#include "io/cgns.hpp"
#include "io/plot3d.hpp"
#include "mesh/airfoil.hpp"
#include "mesh/cgrid.hpp"
#include "mesh/chgrid.hpp"
#include "mesh/grid_quality.hpp"
#include "mesh/hgrid.hpp"

namespace sdeu {

bool is_parabolic_arc(const std::string &airfoil, double *thickness) {
  const std::string tag = "parabolic";
  if (airfoil.compare(0, tag.size(), tag) != 0) return false;
  double tau = 0.03;
  if (airfoil.size() > tag.size()) {
    if (airfoil[tag.size()] != ':') return false;
    const std::string num = airfoil.substr(tag.size() + 1);
    std::size_t used = 0;
    try {
      tau = std::stod(num, &used);
    } catch (const std::exception &) {
      used = 0;
    }
    if (used != num.size() || !(tau > 0.0 && tau < 0.5))
      throw std::runtime_error("-grid_airfoil " + airfoil + ": the thickness ratio must be a number in (0, 0.5)");
  }
  if (thickness) *thickness = tau;
  return true;
}

Grid extrude_grid(const Grid &g2, double depth, int layers) {
  if (g2.dim != 2) throw std::runtime_error("only a 2D grid can be extruded");
  if (!(depth > 0.0)) throw std::runtime_error("extrusion depth must be positive");
  if (layers < 1) throw std::runtime_error("extrusion into " + std::to_string(layers) + " layers: at least one is needed");
  Grid g;
  g.dim = 3;
  for (std::size_t bi = 0; bi < g2.blocks.size(); ++bi) {
    const Block &b2 = g2.blocks[bi];
    Block b;
    b.name = b2.name;
    b.resize(b2.ni, b2.nj, layers);
    for (int k = 0; k <= layers; ++k)
      for (int j = 0; j <= b2.nj; ++j)
        for (int i = 0; i <= b2.ni; ++i) {
          // 3D axes: x chord, y span, z up. The 2D y becomes z, and k runs
          // along −y so that (i, j, k) stays right-handed.
          b.x[b.node(i, j, k)] = b2.x[b2.node(i, j)];
          // k = layers is exactly −depth (the span of the loads' reference area)
          b.y[b.node(i, j, k)] = k == layers ? -depth : -k * (depth / layers);
          b.z[b.node(i, j, k)] = b2.y[b2.node(i, j)];
        }
    g.blocks.push_back(b);
    g.patches.push_back({int(bi), BlockSide::KMin, {0, 0}, {b2.ni, b2.nj}, BoundaryKind::Symmetry});
    g.patches.push_back({int(bi), BlockSide::KMax, {0, 0}, {b2.ni, b2.nj}, BoundaryKind::Symmetry});
  }
  for (const auto &p : g2.patches) {
    BoundaryPatch q = p;
    q.lo = {p.lo[0], 0};
    q.hi = {p.hi[0], layers};
    g.patches.push_back(q);
  }
  // a 2D grid read without patches keeps its j-min wall convention
  if (g2.patches.empty())
    for (std::size_t bi = 0; bi < g2.blocks.size(); ++bi)
      g.patches.push_back({int(bi), BlockSide::JMin, {0, 0}, {g2.blocks[bi].ni, layers}, BoundaryKind::Wall});
  return g;
}

void pitch_grid(Grid &g, double degrees, double x_axis) {
  const double t = degrees * M_PI / 180.0, c = std::cos(t), s = std::sin(t);
  for (auto &b : g.blocks) {
    std::vector<double> &up = g.dim == 2 ? b.y : b.z;
    for (std::size_t n = 0; n < b.node_count(); ++n) {
      const double dx = b.x[n] - x_axis, dy = up[n];
      // nose-up is clockwise in the x–up plane (x downstream)
      b.x[n] = x_axis + c * dx + s * dy;
      up[n] = -s * dx + c * dy;
    }
  }
}

bool is_cgns_file(const std::string &path) {
  const std::string ext = ".cgns";
  if (path.size() <= ext.size()) return false;
  for (std::size_t n = 0; n < ext.size(); ++n)
    if (std::tolower(static_cast<unsigned char>(path[path.size() - ext.size() + n])) != ext[n]) return false;
  return true;
}

std::string resolve_data_path(const std::string &path, const std::string &data_dir) {
  struct stat st;
  if (path.empty() || path[0] == '/' || ::stat(path.c_str(), &st) == 0) return path;
  const std::string in_data = data_dir + "/" + path;
  return ::stat(in_data.c_str(), &st) == 0 ? in_data : path;
}

namespace {

// The 2D C-grid settings of the -grid_ options (a C-grid or a C-H slice).
CGridOptions c_grid_options(const GridSpec &spec) {
  CGridOptions o;
  if (spec.ni > 0) o.ni = spec.ni;
  if (spec.nj > 0) o.nj = spec.nj;
  if (spec.ni_wake > 0) o.ni_wake = spec.ni_wake;
  o.farfield = spec.farfield;
  if (spec.wall_spacing > 0) o.wall_spacing = spec.wall_spacing;
  if (spec.le_spacing > 0) o.le_spacing = spec.le_spacing;
  if (spec.te_spacing > 0) o.te_spacing = spec.te_spacing;
  if (spec.band_x0 >= 0) {
    o.band_x0 = spec.band_x0;
    o.band_x1 = spec.band_x1;
    if (spec.band_spacing > 0) o.band_spacing = spec.band_spacing;
  }
  if (spec.smoothing_iterations >= 0) o.smoothing_iterations = spec.smoothing_iterations;
  return o;
}

Grid make_wing_grid(const GridSpec &spec) {
  const Wing wing = read_wing(resolve_data_path(spec.wing, spec.data_dir), spec.data_dir);
  CHGridOptions o;
  o.slice = c_grid_options(spec);
  o.farfield = spec.farfield;
  o.nk = spec.nk;
  o.nk_wing = spec.nk_wing;
  o.span_farfield = spec.span_farfield;
  if (spec.root_spacing > 0) o.root_spacing = spec.root_spacing;
  if (spec.tip_spacing > 0) o.tip_spacing = spec.tip_spacing;
  return make_ch_grid(wing, o);
}

} // namespace

Grid make_grid(const GridSpec &spec) {
  Grid grid;
  double tau = 0.0;
  if (!spec.file.empty()) {
    grid = is_cgns_file(spec.file) ? read_cgns(spec.file) : read_plot3d(spec.file);
  } else if (!spec.wing.empty()) {
    grid = make_wing_grid(spec);
  } else if (is_parabolic_arc(spec.airfoil, &tau)) {
    HGridOptions o;
    o.thickness = tau;
    if (spec.ni > 0) o.ni = spec.ni;
    if (spec.ni_airfoil > 0) o.ni_airfoil = spec.ni_airfoil;
    if (spec.nj > 0) o.nj = spec.nj;
    if (spec.wall_spacing > 0) o.wall_spacing = spec.wall_spacing;
    if (spec.le_spacing > 0) o.le_spacing = spec.le_spacing;
    if (spec.te_spacing > 0) o.te_spacing = spec.te_spacing;
    grid = make_parabolic_h_grid(o);
  } else {
    const AirfoilGeometry foil = make_airfoil(spec.airfoil, !spec.blunt_te, spec.data_dir);
    grid = make_c_grid(foil, c_grid_options(spec));
  }
  try {
    check_grid(grid);
  } catch (const std::exception &e) {
    if (spec.file.empty()) throw;
    throw std::runtime_error("grid file '" + spec.file + "': " + e.what());
  }
  if (spec.extrude > 0.0) grid = extrude_grid(grid, spec.extrude, spec.extrude_layers);
  if (spec.pitch_deg != 0.0) pitch_grid(grid, spec.pitch_deg, spec.pitch_axis);
  return grid;
}

} // namespace sdeu
