// CGNS grid and solution files: structured multi-block grids with their
// boundary conditions and 1-to-1 interfaces, and cell-centred solutions.
//
// CGNS/SIDS (CFD General Notation System, Standard Interface Data Structures,
// AIAA R-101A; https://cgns.github.io/standard/SIDS): one CGNSBase_t with
// CellDimension / PhysicalDimension, one Zone_t per block (Structured,
// VertexSize / CellSize / VertexSizeBoundary), GridCoordinates_t with
// CoordinateX/Y(/Z), ZoneBC_t of BC_t on PointRange, ZoneGridConnectivity_t of
// GridConnectivity1to1_t (PointRange, PointRangeDonor, Transform), and
// FlowSolution_t at CellCenter. Read and written through the CGNS mid-level
// library (libcgns 3.4, HDF5 files), so ParaView (CGNS reader; "Each solution
// as a block" shows every FlowSolution_t of lfd.cgns) and other CGNS tools
// read what sdeu writes.
//
// sdeu's axes and index order are CGNS's (i fastest; 3D x chord, y span, z
// up; 2D x, y), so coordinates and cell values are stored as they are.
#pragma once

#include <string>
#include <vector>

#include "io/vtk.hpp"
#include "mesh/connectivity.hpp"
#include "mesh/grid.hpp"

namespace sdeu {

// One FlowSolution_t: scalar cell fields (components 1), cells in global
// order as in CellField.
struct CgnsSolution {
  std::string name;
  std::vector<CellField> fields;
};

// Reads base 1 of a CGNS file: every zone a block named after it, in the
// order of the zones' Ordinal_t if each has a distinct one (sdeu writes them),
// else in the library's (alphabetical) order; 2D for CellDimension 2 (PhysicalDimension 2, or 3 with a
// constant CoordinateZ, dropped), 3D for CellDimension 3. Coordinates in
// double or single precision. Boundary conditions become patches:
//   BCWall, BCWallInviscid, BCWallViscous*            -> wall
//   BCFarfield, BCInflow*, BCOutflow*, BCExtrapolate  -> far field
//   BCSymmetryPlane                                   -> symmetry
// (also through FamilySpecified and the family's FamilyBC_t), on a PointRange
// of vertices or of I/J/KFaceCenter faces of one block side. Faces no BC
// covers take sdeu's rule: matched by coordinates, else far field.
// 1-to-1 interfaces of any transform: the donor nodes are snapped onto the
// receiver's where they are not bitwise equal (block_faces.hpp), and every
// interface face is checked to be matched by build_connectivity.
// Throws std::runtime_error naming the file and the problem: missing or
// unreadable file, no or several bases, unstructured zones, rind, missing
// coordinates, BC types it cannot map, PointList BCs, non-1-to-1 or periodic
// connectivity, an interface whose faces do not match, a file without BCs.
Grid read_cgns(const std::string &path);

// Writes the grid, its boundary conditions (every block-boundary face that
// is not an interface: wall / far field / symmetry as the connectivity
// classifies it, so a grid without patches keeps its j-min walls), its 1-to-1
// interfaces (the C-grid wake cut is one of block 0 with itself), and one
// FlowSolution_t at CellCenter per solution. Boundary conditions are
// FamilySpecified, families Wall / FarField / Symmetry with their FamilyBC_t
// (ParaView's CGNS reader loads BC patches only of that form). Writes
// path + ".tmp" and renames it onto path: an existing file is replaced only
// by a complete new one. Throws naming the path, a field or a solution name
// (empty, longer than 32 characters, repeated, wrong size, not finite).
// `conn`: the grid's connectivity if the caller has it (else it is built).
void write_cgns(const Grid &grid, const std::vector<CgnsSolution> &solutions, const std::string &path,
                const Connectivity *conn = nullptr);

// The FlowSolution_t nodes of the file (those of its first zone; every zone
// has them), each field's values gathered over the zones into global cell
// order (for tests and tools). Throws as read_cgns.
std::vector<CgnsSolution> read_cgns_solutions(const std::string &path);

} // namespace sdeu
