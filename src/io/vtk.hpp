// ParaView output: VTK XML StructuredGrid (.vts) files, one per block, and a
// vtkMultiBlockDataSet index (.vtm) that opens all blocks at once.
//
// Format reference: "VTK File Formats", XML formats, StructuredGrid and
// vtkMultiBlockDataSet (https://docs.vtk.org/en/latest/design_documents/
// VTKFileFormats.html). Node and cell ordering of a structured piece is i
// fastest, then j, then k -- the order of sdeu::Block -- so node coordinates
// and per-cell values are written as stored, as binary Float64 in the file's
// appended section (encoding "raw": each array's UInt64 byte count, then its
// little-endian values): exact, and on the LANN grid half the size of the
// ASCII of before (43 -> 21.6 MB) and write_vtk 2.05 % -> 0.13 % of one lfd
// frequency's `perf record` samples. The machine must be little-endian
// (checked at compile time in vtk.cpp).
#pragma once

#include "mesh/grid.hpp"

#include <string>
#include <vector>

namespace sdeu {

// One cell-centred field: `components` (1 = scalar, 3 = vector) values per
// cell, cells in global order (blocks concatenated, i fastest within a block).
struct CellField {
  std::string name;
  int components = 1; // 1 or 3
  std::vector<double> values;
};

// Writes dir/stem_b<N>.vts for every block N (extent 0..ni, 0..nj, 0..nk; a 2D
// block has extent 0..0 in k and z = 0) with every field as <CellData>, then
// dir/stem.vtm referring to the .vts files by their names relative to dir.
// The directory is created if missing. Every file is written atomically
// (write_file_atomically). All fields are checked before anything is written:
// throws std::runtime_error naming the field if its name is empty, its
// components are not 1 or 3, its size is not components * grid.cell_count(),
// or a value is NaN or infinite; also throws if a block's coordinate arrays do
// not match its node count, and on any file system error (naming the path).
void write_vtk(const Grid &grid, const std::vector<CellField> &fields, const std::string &dir,
               const std::string &stem);

} // namespace sdeu
