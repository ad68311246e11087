#include "parallel/block_jacobi_defaults.hpp"

#include <string>

namespace sdeu {

PetscErrorCode block_jacobi_sub_defaults(PC pc, const char *prefix) {
  PetscBool bjacobi, levels_set, ordering_set;
  KSP *sub;
  PetscInt nsub;
  PetscFunctionBeginUser;
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCBJACOBI, &bjacobi));
  if (!bjacobi) PetscFunctionReturn(0);
  const std::string sub_prefix = std::string(prefix) + "sub_";
  PetscCall(PetscOptionsHasName(nullptr, sub_prefix.c_str(), "-pc_factor_levels", &levels_set));
  PetscCall(PetscOptionsHasName(nullptr, sub_prefix.c_str(), "-pc_factor_mat_ordering_type", &ordering_set));
  PetscCall(PCBJacobiGetSubKSP(pc, &nsub, nullptr, &sub));
  for (PetscInt i = 0; i < nsub; ++i) {
    PC sub_pc;
    PetscCall(KSPGetPC(sub[i], &sub_pc));
    if (!levels_set) PetscCall(PCFactorSetLevels(sub_pc, 1));
    if (!ordering_set) PetscCall(PCFactorSetMatOrderingType(sub_pc, MATORDERINGNATURAL));
  }
  PetscFunctionReturn(0);
}

} // namespace sdeu
