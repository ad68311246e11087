// The shipped LANN wing and small C-H grid settings for the tests.
#pragma once

#include <string>

#include "mesh/chgrid.hpp"

namespace sdeu::test_grids {

inline const Wing &lann_wing() {
  static const Wing w = read_wing(std::string(SDEU_DATA_DIR) + "/lann/lann.wing", SDEU_DATA_DIR);
  return w;
}

// C-H settings with per-slice spacings (local chords) coarse enough for few cells.
inline CHGridOptions lann_options(int ni, int ni_wake, int nj, int nk, int nk_wing, double le_spacing,
                                  double te_spacing, double wall_spacing) {
  CHGridOptions o;
  o.slice.ni = ni;
  o.slice.ni_wake = ni_wake;
  o.slice.nj = nj;
  o.slice.le_spacing = le_spacing;
  o.slice.te_spacing = te_spacing;
  o.slice.wall_spacing = wall_spacing;
  o.nk = nk;
  o.nk_wing = nk_wing;
  return o;
}

} // namespace sdeu::test_grids
