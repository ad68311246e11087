// Pieces every sub-command shares: reading the grid and flow options, making
// the grid, turning C++ exceptions from the PETSc-free core into PETSc errors.
#pragma once

#include <petscsys.h>

#include <string>

#include "cli/app.hpp"
#include "io/json.hpp"
#include "mesh/grid_factory.hpp"
#include "physics/flow_conditions.hpp"

namespace sdeu {

// Runs f(); a std::exception becomes a PETSc user-input error with its message.
template <class F> PetscErrorCode guarded(MPI_Comm comm, F &&f) {
  try {
    f();
  } catch (const std::exception &e) {
    SETERRQ(comm, PETSC_ERR_USER_INPUT, "%s", e.what());
  }
  return 0;
}

PetscErrorCode read_grid_spec(GridSpec *spec);
PetscErrorCode read_flow_spec(FlowSpec *spec);
PetscErrorCode make_case_grid(const AppContext &ctx, Grid *grid);
PetscErrorCode prepare_output(const AppContext &ctx);
PetscErrorCode write_json(const AppContext &ctx, const std::string &file, const Json &j);
Json grid_summary(const Grid &grid);

} // namespace sdeu
