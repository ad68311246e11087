// `sdeu unsteady -unsteady_aeroelastic true`: the free response of the
// typical section coupled to the time domain (solvers/unsteady_aeroelastic.hpp).
#pragma once

#include "cli/app.hpp"
#include "mesh/grid.hpp"
#include "physics/flow_conditions.hpp"
#include "solvers/unsteady_aeroelastic.hpp"
#include "solvers/unsteady_solver.hpp"

namespace sdeu {

// The section, the speed, the release and the coupling options, with the
// time-domain options u (periods and steps per period of 2π/ω_α, inner
// tolerance, deformation); checked before any solve.
PetscErrorCode read_aeroelastic_options(const UnsteadyOptions &u, AeroelasticOptions *o);
PetscErrorCode run_aeroelastic(AppContext &ctx, Grid grid, const FlowSpec &flow, const AeroelasticOptions &o);

} // namespace sdeu
