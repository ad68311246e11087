#include "parallel/partition_options.hpp"

#include <stdexcept>

namespace sdeu {

PartitionCut default_partition_cut(const Connectivity &g, int size) {
  PartitionCut cut; // natural: 2D C-grids are cut across the j rings (bench/results/mpi_scaling.md)
  const bool single_3d_block = g.dim == 3 && g.block_cell_offset.size() == 1;
  if (!single_3d_block || size == 1) return cut;
  // The C-H wing grid: its natural ranges are k slabs (a cut across the span).
  // GMRES iterations of the steady LANN solve with ILU(1) per part (block
  // Jacobi; 1 part: 428): 2 parts, cut along k 626, i 569, j 475; 4 parts:
  // j 688, jk 660, ji 600 (bench/results/mpi_scaling.md, LANN section).
  cut.first = 'j';
  if (size > 2) cut.then = 'i';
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
