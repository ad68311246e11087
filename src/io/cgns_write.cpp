// CGNS writer; see cgns.hpp. The topology written is the connectivity's
// (block_faces.hpp), so the file says what the solver sees: every face on a
// block side is in exactly one BC_t or GridConnectivity1to1_t.
#include "io/cgns.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "io/cgns_call.hpp"
#include "mesh/block_faces.hpp"
#include "mesh/connectivity.hpp"

namespace sdeu {

namespace {

constexpr std::size_t kMaxName = 32; // SIDS names: at most 32 characters

CGNS_ENUMT(BCType_t) bc_type(BoundaryKind k) {
  switch (k) {
  case BoundaryKind::Wall: return CGNS_ENUMV(BCWallInviscid);
  case BoundaryKind::FarField: return CGNS_ENUMV(BCFarfield);
  case BoundaryKind::Symmetry: return CGNS_ENUMV(BCSymmetryPlane);
  }
  return CGNS_ENUMV(BCTypeNull);
}

const char *family_name(BoundaryKind k) {
  switch (k) {
  case BoundaryKind::Wall: return "Wall";
  case BoundaryKind::FarField: return "FarField";
  case BoundaryKind::Symmetry: return "Symmetry";
  }
  return "Unknown";
}

// Zone names: the block's, unless empty, too long or taken; then blockN.
std::vector<std::string> zone_names(const Grid &grid) {
  std::vector<std::string> names;
  std::set<std::string> used;
  for (std::size_t b = 0; b < grid.blocks.size(); ++b) {
    std::string n = grid.blocks[b].name;
    if (n.empty() || n.size() > kMaxName || used.count(n) || n.find('/') != std::string::npos) n = "block" + std::to_string(b);
    for (int extra = 0; used.count(n); ++extra) n = "block" + std::to_string(b) + "_" + std::to_string(extra);
    used.insert(n);
    names.push_back(n);
  }
  return names;
}

void check_solutions(const Grid &grid, const std::vector<CgnsSolution> &solutions, const std::string &path) {
  std::set<std::string> names;
  const std::size_t cells = grid.cell_count();
  for (const CgnsSolution &s : solutions) {
    const std::string what = "CGNS file '" + path + "': solution '" + s.name + "'";
    if (s.name.empty() || s.name.size() > kMaxName)
      throw std::runtime_error(what + ": a FlowSolution_t name has 1 to 32 characters");
    if (!names.insert(s.name).second) throw std::runtime_error(what + " appears twice");
    std::set<std::string> fields;
    for (const CellField &f : s.fields) {
      if (f.name.empty() || f.name.size() > kMaxName)
        throw std::runtime_error(what + ": field '" + f.name + "': a field name has 1 to 32 characters");
      if (!fields.insert(f.name).second) throw std::runtime_error(what + ": field '" + f.name + "' appears twice");
      if (f.components != 1 || f.values.size() != cells)
        throw std::runtime_error(what + ": field '" + f.name + "' has " + std::to_string(f.values.size()) + " values in " +
                                 std::to_string(f.components) + " components, expected one per cell (" +
                                 std::to_string(cells) + ")");
      for (std::size_t c = 0; c < cells; ++c)
        if (!std::isfinite(f.values[c]))
          throw std::runtime_error(what + ": field '" + f.name + "' is not finite at cell " + std::to_string(c));
    }
  }
}

// PointRange of a node range: begin then end, 1-based, index_dim each
std::vector<cgsize_t> point_range(const NodeRange &r, int dim) {
  std::vector<cgsize_t> p(2 * dim);
  for (int m = 0; m < dim; ++m) {
    p[m] = r.begin[m] + 1;
    p[dim + m] = r.end[m] + 1;
  }
  return p;
}

void write_zone(const CgnsFile &f, int B, const Grid &grid, int b, const std::vector<std::string> &names,
                const BlockFaces &faces, const std::vector<CgnsSolution> &solutions, std::size_t first_cell) {
  const Block &blk = grid.blocks[b];
  const int dim = grid.dim;
  const std::string zone = "zone '" + names[b] + "'";
  // VertexSize, CellSize, VertexSizeBoundary (0: no boundary-first ordering)
  std::vector<cgsize_t> size;
  if (dim == 3) size = {blk.ni + 1, blk.nj + 1, blk.nk + 1, blk.ni, blk.nj, blk.nk, 0, 0, 0};
  else size = {blk.ni + 1, blk.nj + 1, blk.ni, blk.nj, 0, 0};
  int Z = 0, C = 0;
  f.call(cg_zone_write(f.fn(), B, names[b].c_str(), size.data(), CGNS_ENUMV(Structured), &Z), "writing " + zone);
  // readers list zones sorted by name: the Ordinal keeps sdeu's block order
  f.call(cg_goto(f.fn(), B, "Zone_t", Z, "end"), "reaching " + zone);
  f.call(cg_ordinal_write(b + 1), "writing the ordinal of " + zone);
  const std::vector<double> *xyz[3] = {&blk.x, &blk.y, &blk.z};
  const char *coord[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
  for (int d = 0; d < dim; ++d)
    f.call(cg_coord_write(f.fn(), B, Z, CGNS_ENUMV(RealDouble), coord[d], xyz[d]->data(), &C),
           "writing " + std::string(coord[d]) + " of " + zone);
  std::map<BoundaryKind, int> count;
  for (const BoundaryRange &r : faces.boundaries) {
    if (r.block != b) continue;
    const std::string bc = std::string(family_name(r.kind)) + std::to_string(++count[r.kind]);
    const auto p = point_range(r.range, dim);
    int BC = 0;
    f.call(cg_boco_write(f.fn(), B, Z, bc.c_str(), CGNS_ENUMV(FamilySpecified), CGNS_ENUMV(PointRange), 2, p.data(), &BC),
           "writing BC " + bc + " of " + zone);
    f.call(cg_goto(f.fn(), B, "Zone_t", Z, "ZoneBC_t", 1, "BC_t", BC, "end"), "reaching BC " + bc + " of " + zone);
    f.call(cg_famname_write(family_name(r.kind)), "writing the family of BC " + bc + " of " + zone);
  }
  int n = 0;
  for (const OneToOne &c : faces.interfaces) {
    if (c.block != b) continue;
    const std::string name = "Interface" + std::to_string(++n);
    const auto p = point_range(c.range, dim), q = point_range(c.donor_range, dim);
    int I = 0;
    f.call(cg_1to1_write(f.fn(), B, Z, name.c_str(), names[c.donor].c_str(), p.data(), q.data(), c.transform.data(), &I),
           "writing 1-to-1 " + name + " of " + zone);
  }
  for (const CgnsSolution &s : solutions) {
    int S = 0, F = 0;
    f.call(cg_sol_write(f.fn(), B, Z, s.name.c_str(), CGNS_ENUMV(CellCenter), &S), "writing solution " + s.name + " of " + zone);
    for (const CellField &field : s.fields) {
      f.call(cg_field_write(f.fn(), B, Z, S, CGNS_ENUMV(RealDouble), field.name.c_str(), field.values.data() + first_cell, &F),
             "writing field " + field.name + " of solution " + s.name + " of " + zone);
      // SIDS: Mach and pressure coefficients are nondimensional parameters,
      // not data normalized by the base's (unknown) reference state
      if (field.name == "Mach" || field.name == "CoefPressure") {
        f.call(cg_goto(f.fn(), B, "Zone_t", Z, "FlowSolution_t", S, "DataArray_t", F, "end"), "reaching field " + field.name);
        f.call(cg_dataclass_write(CGNS_ENUMV(NondimensionalParameter)), "writing the data class of " + field.name);
      }
    }
  }
}

} // namespace

void write_cgns(const Grid &grid, const std::vector<CgnsSolution> &solutions, const std::string &path,
                const Connectivity *conn) {
  if (grid.blocks.empty()) throw std::runtime_error("CGNS file '" + path + "': the grid has no blocks");
  check_solutions(grid, solutions, path);
  Connectivity built;
  if (!conn) {
    built = build_connectivity(grid);
    conn = &built;
  }
  const BlockFaces faces = block_faces(grid, *conn);
  const std::vector<std::string> names = zone_names(grid);
  const std::string tmp = path + ".tmp";
  try {
    CgnsFile f(tmp, CG_MODE_WRITE);
    int B = 0, F = 0, BC = 0;
    f.call(cg_base_write(f.fn(), "Base", grid.dim, grid.dim, &B), "writing the base");
    f.call(cg_simulation_type_write(f.fn(), B, CGNS_ENUMV(NonTimeAccurate)), "writing the simulation type");
    // sdeu's variables are nondimensional (free-stream density and sound speed, chord)
    f.call(cg_goto(f.fn(), B, "end"), "reaching the base");
    f.call(cg_dataclass_write(CGNS_ENUMV(NormalizedByUnknownDimensional)), "writing the data class");
    std::set<BoundaryKind> kinds;
    for (const BoundaryRange &r : faces.boundaries) kinds.insert(r.kind);
    for (BoundaryKind k : kinds) {
      f.call(cg_family_write(f.fn(), B, family_name(k), &F), std::string("writing family ") + family_name(k));
      f.call(cg_fambc_write(f.fn(), B, F, "FamBC", bc_type(k), &BC), std::string("writing the BC of family ") + family_name(k));
    }
    std::size_t first_cell = 0;
    for (std::size_t b = 0; b < grid.blocks.size(); ++b) {
      write_zone(f, B, grid, int(b), names, faces, solutions, first_cell);
      first_cell += grid.blocks[b].cell_count();
    }
    f.close();
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("CGNS file '" + path + "': cannot rename " + tmp + " onto it");
  }
}

} // namespace sdeu
