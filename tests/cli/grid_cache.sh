#!/usr/bin/env bash
# The grid cache of an output directory (io/grid_cache.hpp, -grid_cache): the
# later processes of a case read the generated grid instead of generating it
# again, a changed -grid_ option makes a new one, and the loads are those of
# a generated grid, bit for bit.
set -euo pipefail
source "$(dirname "$0")/lib.bash"

stamp() { stat -c %.9Y "$1" 2>/dev/null || echo none; } # seconds, nanoseconds

expect_ok "steady writes the cache" "$SDEU" steady $SMALL -output_dir a
check "grid.cache written" "'$(stamp a/grid.cache)' != 'none'"
first=$(stamp a/grid.cache)
cl1=$(json a/steady.json 'repr(j["CL"])')
expect_ok "steady again in the same directory" "$SDEU" steady $SMALL -output_dir a
check "the second steady read the cache (not rewritten)" "'$(stamp a/grid.cache)' == '$first'"
check "same loads from the cached grid" "$(json a/steady.json 'repr(j["CL"])') == $cl1"

# another -grid_ option: a new grid, not the cached one
cells=$(json a/steady.json 'j["cells"]')
expect_ok "steady, finer grid, same directory" "$SDEU" steady $SMALL -grid_nj 18 -output_dir a
check "a changed option rewrites the cache" "'$(stamp a/grid.cache)' != '$first'"
check "the finer grid was solved" "$(json a/steady.json 'j["cells"]') == $cells // 16 * 18"

# lfd in an empty directory: the complex process makes the grid, the steady
# process it starts reads it; the loads are those of uncached runs
lfd_loads='repr([(r["CL"], r["CM"]) for r in j["results"]])'
expect_ok "lfd with the cache" "$SDEU" lfd $SMALL -lfd_k_red 0.5 -lfd_modes pitch -output_dir c
expect_ok "lfd without" "$SDEU" lfd $SMALL -lfd_k_red 0.5 -lfd_modes pitch -grid_cache false -output_dir d
check "lfd: cached grid gives the same first harmonics, bit for bit" \
  "$(json c/lfd.json "$lfd_loads") == $(json d/lfd.json "$lfd_loads")"
check "-grid_cache false writes none" "'$(stamp d/grid.cache)' == 'none'"
check "lfd: same steady loads" "$(json c/steady.json 'repr(j["CL"])') == $(json d/steady.json 'repr(j["CL"])')"
finish
