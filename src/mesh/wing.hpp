// Wing definition: a planform file of defining stations and the section
// lofted between them (issue 15, item 1).
//
// Planform file (-grid_wing FILE): one defining station per line,
//   y  x_le  z_le  chord  twist_deg  section
// whitespace separated, '#' starts a comment (to the end of the line), blank
// lines ignored. Lengths in any one unit (the C-H generator divides them by
// the root chord). Half wing: the first station is the root at y = 0 (the
// symmetry plane), y strictly increasing to the tip. `section` is anything
// -grid_airfoil accepts (naca0012, nacaMPTT, naca64a010, parabolic:TAU) or a
// Selig file, a relative path being taken relative to the planform file.
// Axes: x chordwise (downstream), y spanwise, z up.
//
// Lofting (linear in local chord fraction): each defining section, as the
// shape make_airfoil builds (blunt trailing edges closed to a point as
// there), is split at its point of smallest x into a lower and an upper
// surface and both are resampled at the same K+1 chord fractions
// x_k = x_0 + (x_K − x_0)(1 − cos(πk/K))/2 (x_0 the section's leading edge,
// x_K its trailing edge; the cosine spacing keeps z ∝ k near a round nose,
// i.e. the points about evenly spaced in arc length there). Between two
// stations the local section is the point-by-point linear interpolation in y
// of those (x/c, z/c) lists, so a section at a defining station is that
// station's section, and midway it is the mean of the two shapes; chord,
// leading edge and twist are interpolated linearly too (a straight-edged
// trapezoidal planform between stations). The twist rotates the local
// section about its leading edge (section point (0,0), i.e. (x_le, z_le)),
// nose up positive. The LANN sections carry their twist in the coordinates,
// so its planform has twist 0.
#pragma once

#include <string>
#include <vector>

#include "mesh/airfoil.hpp"

namespace sdeu {

// A section resampled at common chord fractions: lower and upper surface,
// index 0 the leading edge (both lists share it), K the trailing edge (both
// share it: a sharp trailing edge), in section units (x/c, z/c).
struct ResampledSection {
  std::vector<double> xl, zl, xu, zu;
};

struct WingStation {
  double y = 0.0, x_le = 0.0, z_le = 0.0, chord = 1.0, twist_deg = 0.0;
  std::string section; // as written in the file
  int line = 0;        // line of the planform file, for messages
  ResampledSection shape;
};

// The local section of the wing at one span position: its planform values and
// its shape in local chord units (twisted about the leading edge (0,0)).
struct WingSection {
  double y = 0.0, x_le = 0.0, z_le = 0.0, chord = 1.0, twist_deg = 0.0;
  AirfoilGeometry shape;
};

struct Wing {
  std::string file;
  std::vector<WingStation> stations;

  double semispan() const { return stations.back().y; }
  double root_chord() const { return stations.front().chord; }
  // Area of the straight-edged planform between the stations (half wing).
  double planform_area() const;
};

constexpr int kWingSectionPoints = 400; // K: intervals per resampled surface

// Reads and resamples a planform file; throws std::runtime_error naming the
// file, the line and the bad value (malformed line, non-increasing y, first y
// not 0, chord <= 0, unknown or unreadable section, fewer than 2 stations).
Wing read_wing(const std::string &path, const std::string &data_dir);

// The lofted section at span position y (clamped to [0, semispan]).
WingSection wing_section_at(const Wing &wing, double y);

// Resampling of one section shape (see above); throws if a surface is not
// single-valued in x.
ResampledSection resample_section(const AirfoilGeometry &g, int K = kWingSectionPoints);

// The shape of a resampled (x/c, z/c) section rotated by `twist_deg` nose up
// about (0,0), as a closed AirfoilGeometry (trailing edge → lower → leading
// edge → upper → trailing edge).
AirfoilGeometry section_geometry(const std::string &name, const ResampledSection &r, double twist_deg);

} // namespace sdeu
