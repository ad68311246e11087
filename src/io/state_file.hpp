// The converged steady state, written by a steady solve and read by later
// solves (restart, linearised frequency-domain solves about that state).
//
// Format (plain text, portable, exact: every double is written with 17
// significant digits by std::to_chars and read back by std::from_chars, which
// round-trips every finite double bit for bit, -0.0 included; locale-free):
//
//   # sdeu steady state             <- comment lines start with '#'
//   format = sdeu-state 2
//   dim = 2                          <- 2 or 3
//   cells = 1200                     <- global cell count
//   nvar = 4                         <- values per cell
//   mach = 0.80000000000000004
//   alpha_deg = 1.25
//   gamma = 1.3999999999999999
//   muscl_order = 2                  <- the scheme the state is a solution of
//   limiter_k = 1
//   entropy_fix = 0.050000000000000003
//   farfield_vortex = 0              <- 0 or 1
//   grid_signature = 2d 120x10x0 fnv1a64=8c2f...   (rest of the line)
//   data
//   <nvar values of cell 0, separated by one space>
//   ...                              <- exactly `cells` lines, global cell order
//   end
//
// Header lines are "key = value" in any order; every key above is required,
// once, and unknown keys are refused. Format 1 (sdeu before the scheme keys)
// is still read: its header lacks muscl_order … farfield_vortex, and
// StateHeader::has_scheme is false (a restart may start from it; a
// linearization about it is refused, see state_mismatch). Values q are per cell, variable fastest:
// q[c * nvar + v]. The trailing "end" line makes a file cut at a line break
// detectable as truncated.
#pragma once

#include "mesh/grid.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace sdeu {

struct StateHeader {
  int dim = 2;
  std::size_t cells = 0;
  int nvar = 0;
  double mach = 0.0, alpha_deg = 0.0, gamma = 1.4;
  // the discretization the state solves (FlowSpec's fields of the same names)
  bool has_scheme = true; // false: a format-1 file, which does not record them
  int muscl_order = 2;
  double limiter_k = 1.0, entropy_fix = 0.05;
  bool farfield_vortex = false;
  std::string grid_signature; // grid_signature(grid) of the grid the state belongs to
};

// "" if a state with header `found` is a solution of the problem `expected`
// describes (same dim, grid, flow and scheme), otherwise the first field that
// differs, named by the option that sets it, with both values:
//   "-muscl_limiter_k is 1 in the state file, 2 in this run"
// Reals compare to 1e-12 relative (they round-trip exactly; the margin only
// forgives a value given as different text, 0.05 vs 5e-2 do not differ). A
// header without the scheme (format 1) is a mismatch too.
std::string state_mismatch(const StateHeader &found, const StateHeader &expected);

// "<dim>d <ni>x<nj>x<nk>+<ni>x<nj>x<nk>... fnv1a64=<16 hex digits>": the block
// cell counts and a 64-bit FNV-1a hash of dim, the block counts and the IEEE
// bit patterns of all node coordinates (x, y and, in 3D, z of every block, in
// order), taken byte by byte in little-endian order on every machine. Any
// change of one coordinate bit changes it (with overwhelming probability).
std::string grid_signature(const Grid &grid);

// Writes the state atomically (write_file_atomically). Throws
// std::runtime_error naming the path if q.size() != cells * nvar, dim is not
// 2 or 3, nvar < 1, cells == 0, mach/alpha_deg/gamma or a value of q is NaN or
// infinite, the signature holds a line break, or writing fails.
void write_state(const std::string &path, const StateHeader &header, const std::vector<double> &q);

// Reads a state file; stores its header in *header if header is not null and
// returns q (cells * nvar values). Throws std::runtime_error naming the file
// and the problem: missing/unreadable file, bad header (missing, repeated,
// unknown or malformed key, wrong format version), a data line with the wrong
// number of values or a non-numeric value (with its line number), a NaN or
// infinite value, too few data lines (truncated) or anything after "end".
// Checking the signature against the grid of the solve is the caller's job.
std::vector<double> read_state(const std::string &path, StateHeader *header);

} // namespace sdeu
