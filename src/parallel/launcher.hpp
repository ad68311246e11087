// Whether this process was started by an MPI launcher (mpirun, srun): the
// variables they set in their processes' environment. Header-only and free
// of MPI: the dispatcher `sdeu` (no PETSc, no MPI) asks it too.
#pragma once

#include <cstdlib>

namespace sdeu {

inline bool started_by_launcher() {
  for (const char *launched : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "SLURM_STEP_ID"})
    if (std::getenv(launched)) return true;
  return false;
}

} // namespace sdeu
