// Names of the enums of grid.hpp, as used in log messages, error messages and
// input files (lower case, as the side names imin/imax/... of the block
// faces are usually written in multi-block CFD grid and boundary-condition
// files such as Plot3D .nmf / CGNS-style connectivity listings).
#include "mesh/grid.hpp"

namespace sdeu {

const char *boundary_kind_name(BoundaryKind k) {
  switch (k) {
  case BoundaryKind::Wall: return "wall";
  case BoundaryKind::FarField: return "farfield";
  case BoundaryKind::Symmetry: return "symmetry";
  }
  return "unknown";
}

const char *block_side_name(BlockSide s) {
  switch (s) {
  case BlockSide::IMin: return "imin";
  case BlockSide::IMax: return "imax";
  case BlockSide::JMin: return "jmin";
  case BlockSide::JMax: return "jmax";
  case BlockSide::KMin: return "kmin";
  case BlockSide::KMax: return "kmax";
  }
  return "unknown";
}

} // namespace sdeu
