// `sdeu grid`: make or read the grid, check it, write grid.xyz (Plot3D),
// grid.cgns (CGNS, with boundary conditions and 1-to-1 interfaces) and
// grid.json (cells, volumes, skewness, aspect ratio, boundary faces).
#include "cli/app_common.hpp"
#include "io/cgns.hpp"
#include "io/plot3d.hpp"
#include "mesh/grid_quality.hpp"

namespace sdeu {

PetscErrorCode app_grid(AppContext &ctx) {
  PetscLogStage stage;
  Grid grid;
  PetscFunctionBeginUser;
  PetscCall(PetscLogStageRegister("Grid", &stage));
  PetscCall(PetscLogStagePush(stage));
  PetscCall(make_case_grid(ctx, &grid));
  PetscCall(check_options_used(ctx, nullptr));
  PetscCall(prepare_output(ctx));
  Json j;
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(ctx.comm, &rank));
  // under mpirun every rank holds the whole grid (made or read by each, as
  // for the solvers); the first rank writes it
  PetscCall(guarded(ctx.comm, [&] {
    if (rank == 0) write_plot3d(grid, ctx.output_dir + "/grid.xyz");
    if (rank == 0) write_cgns(grid, {}, ctx.output_dir + "/grid.cgns");
    j = grid_summary(grid);
  }));
  j["case"] = ctx.case_name;
  j["grid_file"] = "grid.xyz";
  PetscCall(write_json(ctx, "grid.json", j));
  if (!ctx.quiet)
    PetscCall(PetscPrintf(ctx.comm, "sdeu grid: %s\n%s  written to %s/grid.xyz, grid.cgns, grid.json\n", ctx.case_name.c_str(),
                          format_grid_quality(assess_grid(grid)).c_str(), ctx.output_dir.c_str()));
  PetscCall(PetscLogStagePop());
  PetscFunctionReturn(0);
}

} // namespace sdeu
