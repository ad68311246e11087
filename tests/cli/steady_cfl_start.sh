#!/usr/bin/env bash
# -steady_freestream_cfl_initial: the initial CFL of the solve that starts
# from the free stream (the coarsest grid of the sequencing, or the grid
# itself without it); a grid started from an interpolated coarse solution or
# a restart keeps -steady_cfl_initial. The first step's CFL is in steady.json.
set -euo pipefail
source "$(dirname "$0")/lib.bash"

first_cfl='j["history"][0]["cfl"]'
expect_ok "no sequencing, free-stream start at CFL 37" "$SDEU" steady $SMALL -steady_grid_sequencing 0 \
  -steady_freestream_cfl_initial 37 -output_dir a
check "the first step ran at CFL 37" "$(json a/steady.json "$first_cfl") == 37"
expect_ok "a restart from it at Mach 1.5" "$SDEU" steady $SMALL -mach 1.5 -steady_restart a/steady.state \
  -steady_freestream_cfl_initial 37 \
  -output_dir b
check "a restart keeps -steady_cfl_initial (10)" "$(json b/steady.json "$first_cfl") == 10"
expect_ok "with sequencing" "$SDEU" steady $SMALL -grid_ni 120 -grid_ni_airfoil 60 -grid_nj 32 \
  -steady_freestream_cfl_initial 37 -steady_cfl_initial 11 -output_dir c
check "a coarse grid was solved first" "$(json c/steady.json 'len(j["coarse_grids"])') >= 1"
check "the fine grid, started from it, at -steady_cfl_initial 11" "$(json c/steady.json "$first_cfl") == 11"
expect_fail "a negative CFL is refused" "steady_freestream_cfl_initial" "$SDEU" steady $SMALL \
  -steady_freestream_cfl_initial -1 -output_dir d
finish
