// The generated grid of a case, kept in its output directory (grid.cache) so
// that the later processes of the case read it instead of generating it
// again: `sdeu lfd` and `sdeu run` start a real and a complex process, and
// each used to pay the grid generator with its elliptic smoothing
// (bench/whole_process.py, table "Where the time goes").
//
// The file is valid for one generator input only. Its first lines are
//   sdeu-grid-cache 1
//   <signature>
// where the signature names every -grid_ option (GridSpec, exact to 17
// digits), the FNV-1a hash of every input file the generator reads (a Selig
// airfoil, a wing planform and the section files beside it) and the size and
// modification time of both solver programs (a rebuilt generator never reads
// a grid made by an older one). The grid follows in binary, host byte order
// (the cache is read on the machine that wrote it): blocks with their node
// coordinates (bit for bit: the loads of a cached grid are those of a
// generated one), patches, and an end mark. A missing, truncated or foreign
// file is simply a miss.
#pragma once

#include <string>

#include "mesh/grid.hpp"
#include "mesh/grid_factory.hpp"

namespace sdeu {

// The signature of the grid `spec` generates; `programs` are the files whose
// size and time stamp join it (the solver executables).
std::string grid_cache_signature(const GridSpec &spec, const std::vector<std::string> &programs);

// Reads the cached grid at `path` into *grid when the file carries
// `signature`; false (and *grid untouched) otherwise.
bool read_grid_cache(const std::string &path, const std::string &signature, Grid *grid);

// Writes the grid atomically (write_file_atomically); throws naming the path.
void write_grid_cache(const std::string &path, const std::string &signature, const Grid &grid);

} // namespace sdeu
