// The reference geometry of a case in its result files (steady.json,
// lfd.json, unsteady.json): what the coefficients and k_red are relative to.
#pragma once

#include "io/json.hpp"
#include "mesh/reference_geometry.hpp"
#include "physics/loads.hpp"

namespace sdeu {

inline void put_reference(Json &j, const ReferenceGeometry &ref, const LoadAxes &axes) {
  j["ref_chord"] = ref.chord;
  j["ref_area"] = ref.area;
  j["ref_leading_edge_x"] = ref.x_le;
  j["ref_leading_edge_up"] = ref.z_le;
  j["moment_axis_x"] = axes.moment_axis;
  j["moment_axis_up"] = axes.reference_up;
}

} // namespace sdeu
