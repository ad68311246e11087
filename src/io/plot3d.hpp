// Plot3D grid files, formatted (ASCII) variant: the de-facto exchange format
// of structured multi-block CFD grids (NASA PLOT3D, Walatka et al., NASA
// TM-101067, 1990), read and written by Pointwise, ICEM, Tecplot, ParaView.
//
// Layouts (numbers separated by white space, line breaks insignificant):
//   multi-block 2D: nblocks; ni nj per block; per block all x then all y
//   multi-block 3D: nblocks; ni nj nk per block; per block all x, all y, all z
//   single-block ("whole") 2D / 3D: the same without the nblocks line
// with i fastest, then j, then k, i.e. the node order of sdeu::Block. The
// counts in the file are NODE counts (ni+1 of sdeu::Block).
#pragma once

#include "mesh/grid.hpp"

#include <string>

namespace sdeu {

// Writes a 2D grid as multi-block 2D and a 3D grid as multi-block 3D, every
// coordinate with 17 significant digits (std::to_chars, "%.17g", independent
// of the C locale) so that read_plot3d gives back the same bits. Writes
// path + ".tmp" and renames it onto path, so an existing file is replaced
// only by a complete new one. Throws std::runtime_error naming the path.
void write_plot3d(const Grid &grid, const std::string &path);

// Reads a formatted multi-block or single-block Plot3D grid, 2D or 3D. The
// layout is found from the header and the number of values (a file fitting
// more than one is read in the order multi-block 2D, multi-block 3D,
// single-block 2D, single-block 3D); dim_hint = 2 or 3 allows only that
// dimension, 0 any. Fortran exponents (1.5D+00) are accepted. Blocks are named
// "block0", "block1", ...; in 2D nk = 0 and z = 0.
// No boundary patches are set: the caller applies its default boundary
// convention (e.g. Wall patches on the airfoil faces) to the grid read.
// Throws std::runtime_error naming the file and the problem: missing or
// unreadable file, non-numeric token (index and line), too few or too many
// values for the declared node counts, a node count < 2, NaN/Inf coordinates.
Grid read_plot3d(const std::string &path, int dim_hint = 0);

} // namespace sdeu
