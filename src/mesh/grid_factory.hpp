// The grid a case asks for: generated (C-grid around an airfoil, H-grid
// around a parabolic arc, C-H grid around a wing) or read from a Plot3D
// file, then checked. The
// specification is a plain struct filled from the -grid_ options.
#pragma once

#include <string>

#include "mesh/grid.hpp"

namespace sdeu {

struct GridSpec {
  std::string airfoil = "naca0012"; // naca00tt | nacaMPtt | naca64a010 | parabolic:TAU | Selig file
  std::string file;                 // grid to read instead: CGNS (*.cgns) or Plot3D
  std::string wing;                 // planform file (wing.hpp): C-H wing grid (chgrid.hpp)
  int nk = 40, nk_wing = 28;        // C-H: spanwise cells, total and on the wing
  double span_farfield = -1.0;      // C-H: y of the spanwise far field, root chords (< 0: default)
  double root_spacing = -1.0, tip_spacing = -1.0; // C-H: spanwise cell sizes / semispan (< 0: default)
  int ni = -1;                      // −1: the generator's default
  int nj = 30;
  int ni_wake = 20;
  int ni_airfoil = 60;
  double farfield = 20.0;
  double wall_spacing = -1.0, le_spacing = -1.0, te_spacing = -1.0; // < 0: default
  double band_x0 = -1.0, band_x1 = -1.0, band_spacing = -1.0;
  bool blunt_te = false;
  int smoothing_iterations = -1;
  double extrude = 0.0; // > 0: a 3D extrusion of this depth (the 2D case on the 3D path)
  int extrude_layers = 1; // cell layers over the depth
  double pitch_deg = 0.0;   // rotate the whole grid nose-up about (pitch_axis, 0)
  double pitch_axis = 0.25;
  std::string data_dir = SDEU_DATA_DIR;
};

// Builds and checks the grid; throws std::runtime_error naming the problem.
Grid make_grid(const GridSpec &spec);

// `layers` equal cell layers along the span over `depth` (3D axes: x chord,
// y span, z up; the 2D y becomes z) with symmetry planes on both k faces: a
// constant-section wing between two symmetry planes, whose solution is the
// 2D one, solved by the 3D code.
Grid extrude_grid(const Grid &g2, double depth, int layers = 1);

// Rigid nose-up rotation of every node about (x_axis, 0) in the chord–up plane.
void pitch_grid(Grid &g, double degrees, double x_axis);

// A -grid_file ending in .cgns (any case) is CGNS (io/cgns.hpp), anything else Plot3D.
bool is_cgns_file(const std::string &path);

bool is_parabolic_arc(const std::string &airfoil, double *thickness = nullptr);

// A data file as given when it exists, else under data_dir (so that case
// files name shipped data, e.g. "lann/lann.wing", from any directory).
std::string resolve_data_path(const std::string &path, const std::string &data_dir);

} // namespace sdeu
