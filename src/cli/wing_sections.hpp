// Spanwise section output of a wing (3D grids): c_p along the cuts at the
// stations -wing_stations (mesh/wing_section.hpp), section c_l, c_d, c_m
// (physics/section_loads.hpp) for the JSON results, and the wall-face c_p
// of the whole surface for the planform contour plots.
//
// Files (all written by the sub-commands through these rows):
//   steady_sections.csv             eta, x_c, x, z, upper, cp
//   lfd_sections_<mode>_k<k>.csv    eta, x_c, x, z, upper, cp_mean, cp_re, cp_im
//   unsteady_<mode>_k<k>_sections.csv  the same from the time domain
//   steady_surface_cp.csv           x, y, z, upper, cp           (one row per wall face)
//   lfd_surface_cp_<mode>_k<k>.csv  x, y, z, upper, cp_mean, cp_re, cp_im
// Section rows are the cut segments' midpoints with their face's c_p
// (piecewise constant per face, as the finite-volume wall pressure is),
// sorted by station, side (lower 0, upper 1) and x/c.
#pragma once

#include <petscsys.h>

#include <array>
#include <complex>
#include <string>
#include <vector>

#include "io/json.hpp"
#include "mesh/motion_modes.hpp"
#include "mesh/wing_section.hpp"
#include "physics/surface.hpp"

namespace sdeu {

// -wing_stations η1,η2,...: on a 3D grid default 0.325,0.65 (the LANN
// stations), "none" for no sections; on a 2D grid none, and an error if given.
struct WingStations {
  std::vector<double> eta;
  bool given = false; // on the command line or in the case: a station that cannot be cut is an error
};
PetscErrorCode read_wing_stations(MPI_Comm comm, int dim, WingStations *stations);

// The wall faces (order of surface_pressure), their centres and sides, and
// the sections.
struct WingSurface {
  std::vector<std::size_t> faces;
  std::vector<std::array<double, 3>> centre;
  std::vector<char> upper;
  std::vector<WingSection> sections;
};

// From the wall points of surface_pressure on the mean grid; also their
// c_p (the steady c_p, or the mean flow's about which lfd linearizes) in *cp.
// A default station that cannot be cut (a 3D grid without a wing: no wall,
// a wall that does not reach it) is left out with a note on stderr; a
// station asked for is an error, naming it.
WingSurface make_wing_surface(const Connectivity &conn, const std::vector<double> &X,
                              const std::vector<SurfacePoint<double>> &sp, const WingStations &stations,
                              std::vector<double> *cp = nullptr);

// What the JSON files say about the section loads' conventions.
extern const char *const kSectionConventions;

// Section c_p rows; `cp1` (first harmonic per face) may be null (steady).
std::vector<std::vector<double>> section_cp_rows(const WingSurface &w, const std::vector<double> &X,
                                                 const std::vector<double> &cp,
                                                 const std::vector<std::complex<double>> *cp1);
std::vector<std::string> section_cp_columns(bool harmonic);
std::vector<std::vector<double>> surface_cp_rows(const WingSurface &w, const std::vector<double> &cp,
                                                 const std::vector<std::complex<double>> *cp1);
std::vector<std::string> surface_cp_columns(bool harmonic);

// Steady sections for steady.json: [{eta, y, chord, x_le, z_le, x_te, z_te,
// twist_deg, cl, cd, cm}, ...].
Json steady_sections_json(const WingSurface &w, const std::vector<double> &X, const std::vector<double> &cp,
                          double alpha, double moment_axis);

// First harmonics of the section loads of one lfd solution: the c_p
// harmonic, the grid perturbation of the mode (the cut's material points
// move with it) and the body-fixed moment reference point.
// [{eta, cl: [re, im], cd, cm}, ...]
Json lfd_sections_json(const WingSurface &w, const std::vector<double> &X, const std::vector<double> &dX,
                       const MotionMode &mode, const std::vector<double> &cp,
                       const std::vector<std::complex<double>> &cp1, double alpha, double moment_axis);

// The geometry of the sections for lfd.json: [{eta, y, chord, x_le, ...}].
Json section_geometry_json(const WingSurface &w, double moment_axis);

} // namespace sdeu
