#include "parallel/partition_options.hpp"

#include <stdexcept>

namespace sdeu {

PartitionCut default_partition_cut(const Connectivity &g, int size) {
  PartitionCut cut; // natural: 2D C-grids are cut across the j rings (bench/results/mpi_scaling.md)
  const bool single_3d_block = g.dim == 3 && g.block_cell_offset.size() == 1;
  if (!single_3d_block || size == 1) return cut;
  // The C-H wing grid: its natural ranges are k slabs (a cut across the span).
  // Block Jacobi's iterations on the LANN paper grid (README, "The LANN wing
  // on 2 ranks"), steady GMRES (1 rank 428) and lfd FBiCGStab (1 rank 48):
  // 2 parts, cut k 626 / 80, i 569 / 182, j 475 / 60; 4 parts: k 100 (lfd),
  // j 688 / 90, ji 600 / 182, jk 660 / 89. A cut round the C (i, at the
  // leading edge) costs lfd most; jk is the best of both past 2 ranks.
  cut.first = 'j';
  if (size > 2) cut.then = 'k';
  return cut;
}

PetscErrorCode partition_cut_from_options(MPI_Comm comm, const Connectivity &g, PartitionCut *cut) {
  char name[32] = "";
  PetscBool set = PETSC_FALSE;
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  *cut = default_partition_cut(g, size);
  PetscCall(PetscOptionsGetString(nullptr, nullptr, "-grid_partition", name, sizeof name, &set));
  if (!set) PetscFunctionReturn(0);
  try {
    *cut = parse_partition_cut(name);
  } catch (const std::invalid_argument &e) {
    SETERRQ(comm, PETSC_ERR_USER_INPUT, "-grid_partition %s: %s", name, e.what());
  }
  PetscFunctionReturn(0);
}

} // namespace sdeu
