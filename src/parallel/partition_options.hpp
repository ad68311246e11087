// The cut of a distributed run (mesh/partition.hpp) from -grid_partition,
// or the default for the grid and the number of ranks.
#pragma once

#include <petscsys.h>

#include "mesh/partition.hpp"

namespace sdeu {

// The default: natural, but on a single-block 3D grid (the C-H wing grid)
// j on 2 ranks and jk on more (the measurements are in the .cpp).
PartitionCut default_partition_cut(const Connectivity &global, int size);

// -grid_partition natural|i|j|k|jk|...; unset: the default. An unknown
// name: an error naming it.
PetscErrorCode partition_cut_from_options(MPI_Comm comm, const Connectivity &global, PartitionCut *cut);

} // namespace sdeu
