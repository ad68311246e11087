// CGNS reader; see cgns.hpp. What sdeu cannot represent (unstructured zones,
// rind, overset or point-list connectivity, BC types without a meaning for
// the Euler equations here) is refused by name rather than guessed at.
#include "io/cgns.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "io/cgns_call.hpp"
#include "mesh/block_faces.hpp"
#include "mesh/connectivity.hpp"

namespace sdeu {

namespace {

std::string bc_type_name(CGNS_ENUMT(BCType_t) t) { return cg_BCTypeName(t); }

// sdeu's boundary kind of a CGNS BC type; false if it has none
bool boundary_kind(CGNS_ENUMT(BCType_t) t, BoundaryKind *k) {
  switch (t) {
  case CGNS_ENUMV(BCWall):
  case CGNS_ENUMV(BCWallInviscid):
  case CGNS_ENUMV(BCWallViscous):
  case CGNS_ENUMV(BCWallViscousHeatFlux):
  case CGNS_ENUMV(BCWallViscousIsothermal): *k = BoundaryKind::Wall; return true;
  case CGNS_ENUMV(BCFarfield):
  case CGNS_ENUMV(BCInflow):
  case CGNS_ENUMV(BCInflowSubsonic):
  case CGNS_ENUMV(BCInflowSupersonic):
  case CGNS_ENUMV(BCOutflow):
  case CGNS_ENUMV(BCOutflowSubsonic):
  case CGNS_ENUMV(BCOutflowSupersonic):
  case CGNS_ENUMV(BCExtrapolate): *k = BoundaryKind::FarField; return true;
  case CGNS_ENUMV(BCSymmetryPlane): *k = BoundaryKind::Symmetry; return true;
  default: return false;
  }
}

struct Reader {
  CgnsFile f;
  int B = 1, cell_dim = 0, phys_dim = 0;
  std::vector<std::string> zones; // per block
  std::vector<int> zid;           // per block: its zone's index in the library

  explicit Reader(const std::string &path) : f(path, CG_MODE_READ) {
    int nbases = 0, nzones = 0;
    f.call(cg_nbases(f.fn(), &nbases), "counting bases");
    if (nbases != 1) fail("it has " + std::to_string(nbases) + " bases (CGNSBase_t); sdeu reads files with one");
    char name[33];
    f.call(cg_base_read(f.fn(), B, name, &cell_dim, &phys_dim), "reading the base");
    if (cell_dim != 2 && cell_dim != 3)
      fail("CellDimension " + std::to_string(cell_dim) + " (sdeu grids are 2D or 3D)");
    if (phys_dim < cell_dim || phys_dim > 3)
      fail("PhysicalDimension " + std::to_string(phys_dim) + " with CellDimension " + std::to_string(cell_dim));
    f.call(cg_nzones(f.fn(), B, &nzones), "counting zones");
    if (nzones < 1) fail("base '" + std::string(name) + "' has no zones");
    for (int Z = 1; Z <= nzones; ++Z) {
      CGNS_ENUMT(ZoneType_t) type;
      cgsize_t size[9];
      f.call(cg_zone_read(f.fn(), B, Z, name, size), "reading zone " + std::to_string(Z));
      f.call(cg_zone_type(f.fn(), B, Z, &type), "reading the type of zone '" + std::string(name) + "'");
      if (type != CGNS_ENUMV(Structured))
        fail("zone '" + std::string(name) + "' is " + cg_ZoneTypeName(type) + " (sdeu reads structured zones)");
      zones.push_back(name);
      zid.push_back(Z);
    }
    // The library lists zones sorted by name; sdeu's writer records the
    // block order in each zone's Ordinal_t, which then orders the blocks.
    std::vector<int> ordinal(nzones, 0);
    bool ordered = true;
    for (int Z = 1; Z <= nzones && ordered; ++Z)
      ordered = cg_goto(f.fn(), B, "Zone_t", Z, "end") == CG_OK && cg_ordinal_read(&ordinal[Z - 1]) == CG_OK;
    std::vector<int> sorted = ordinal;
    std::sort(sorted.begin(), sorted.end());
    if (ordered && std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end()) {
      std::vector<int> idx(nzones);
      for (int n = 0; n < nzones; ++n) idx[n] = n;
      std::sort(idx.begin(), idx.end(), [&](int a, int b) { return ordinal[a] < ordinal[b]; });
      std::vector<std::string> names(nzones);
      for (int n = 0; n < nzones; ++n) names[n] = zones[idx[n]], zid[n] = idx[n] + 1;
      zones = names;
    }
  }

  [[noreturn]] void fail(const std::string &what) const {
    throw std::runtime_error("CGNS file '" + f.path() + "': " + what);
  }
  std::string zone(int b) const { return "zone '" + zones[b] + "'"; }
  // the block of a zone name, −1 if none
  int block_of(const std::string &name) const {
    const auto it = std::find(zones.begin(), zones.end(), name);
    return it == zones.end() ? -1 : int(it - zones.begin());
  }

  Block read_block(int b) {
    const int Z = zid[b];
    char name[33];
    cgsize_t size[9];
    f.call(cg_zone_read(f.fn(), B, Z, name, size), "reading " + zone(b));
    Block blk;
    blk.name = name;
    for (int m = 0; m < cell_dim; ++m)
      if (size[m] < 2) fail(zone(b) + " has " + std::to_string(size[m]) + " vertices along index " + std::to_string(m + 1));
    blk.resize(int(size[0]) - 1, int(size[1]) - 1, cell_dim == 3 ? int(size[2]) - 1 : 0);
    // rind planes would shift every index of the zone; sdeu has no use for them
    int rind[6] = {0, 0, 0, 0, 0, 0};
    if (cg_goto(f.fn(), B, "Zone_t", Z, "GridCoordinates", 0, "end") == CG_OK && cg_rind_read(rind) == CG_OK)
      for (int m = 0; m < 2 * cell_dim; ++m)
        if (rind[m] != 0) fail(zone(b) + ": GridCoordinates has rind planes (not supported)");
    int ncoords = 0;
    f.call(cg_ncoords(f.fn(), B, Z, &ncoords), "counting the coordinates of " + zone(b));
    std::vector<std::string> have;
    for (int C = 1; C <= ncoords; ++C) {
      CGNS_ENUMT(DataType_t) type;
      f.call(cg_coord_info(f.fn(), B, Z, C, &type, name), "reading the coordinates of " + zone(b));
      have.push_back(name);
    }
    const cgsize_t rmin[3] = {1, 1, 1}, rmax[3] = {size[0], size[1], cell_dim == 3 ? size[2] : 1};
    std::vector<double> *dst[3] = {&blk.x, &blk.y, &blk.z};
    const char *want[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
    for (int d = 0; d < phys_dim; ++d) {
      if (std::find(have.begin(), have.end(), want[d]) == have.end())
        fail(zone(b) + " has no " + want[d] + " (sdeu reads Cartesian coordinates)");
      std::vector<double> z2;
      std::vector<double> &out = d < cell_dim ? *dst[d] : z2;
      out.resize(blk.node_count());
      // the library converts RealSingle to RealDouble
      f.call(cg_coord_read(f.fn(), B, Z, want[d], CGNS_ENUMV(RealDouble), rmin, rmax, out.data()),
             std::string("reading ") + want[d] + " of " + zone(b));
      for (std::size_t n = 0; n < out.size(); ++n)
        if (!std::isfinite(out[n])) fail(zone(b) + ": " + want[d] + " is not finite at vertex " + std::to_string(n));
      // a 2D grid in 3D space: it must lie in a plane z = const
      for (std::size_t n = 0; d >= cell_dim && n < out.size(); ++n)
        if (out[n] != out[0])
          fail(zone(b) + ": a 2D zone (CellDimension 2) whose CoordinateZ is not constant (" + std::to_string(out[0]) +
               " and " + std::to_string(out[n]) + ")");
    }
    return blk;
  }

  // The BC type behind a FamilySpecified BC: its family's FamilyBC_t
  CGNS_ENUMT(BCType_t) family_bc(int b, int BC, const std::string &bc) {
    const int Z = zid[b];
    char fam[33], name[33];
    f.call(cg_goto(f.fn(), B, "Zone_t", Z, "ZoneBC_t", 1, "BC_t", BC, "end"), "reaching BC " + bc + " of " + zone(b));
    if (cg_famname_read(fam) != CG_OK) fail("BC '" + bc + "' of " + zone(b) + " is FamilySpecified but names no family");
    // CGNS 4 writers may give the family as a path, /Base/Family
    std::string family = fam;
    if (family.find('/') != std::string::npos) family = family.substr(family.rfind('/') + 1);
    int nfam = 0;
    f.call(cg_nfamilies(f.fn(), B, &nfam), "counting families");
    for (int F = 1; F <= nfam; ++F) {
      int nboco = 0, ngeo = 0;
      f.call(cg_family_read(f.fn(), B, F, name, &nboco, &ngeo), "reading family " + std::to_string(F));
      if (std::string(name) != family) continue;
      if (nboco < 1) fail("family '" + family + "' of BC '" + bc + "' of " + zone(b) + " has no FamilyBC_t");
      CGNS_ENUMT(BCType_t) type;
      f.call(cg_fambc_read(f.fn(), B, F, 1, name, &type), "reading the FamilyBC_t of family " + family);
      return type;
    }
    fail("BC '" + bc + "' of " + zone(b) + " names family '" + family + "', which the base does not have");
  }

  void read_bcs(int b, const Block &blk, std::vector<BoundaryPatch> &patches) {
    const int Z = zid[b];
    int nbc = 0;
    f.call(cg_nbocos(f.fn(), B, Z, &nbc), "counting the BCs of " + zone(b));
    for (int BC = 1; BC <= nbc; ++BC) {
      char name[33];
      CGNS_ENUMT(BCType_t) type;
      CGNS_ENUMT(PointSetType_t) ptset;
      CGNS_ENUMT(DataType_t) normal_type;
      CGNS_ENUMT(GridLocation_t) location;
      cgsize_t npnts = 0, normal_size = 0;
      int normal_index[3], ndataset = 0;
      f.call(cg_boco_info(f.fn(), B, Z, BC, name, &type, &ptset, &npnts, normal_index, &normal_size, &normal_type, &ndataset),
             "reading BC " + std::to_string(BC) + " of " + zone(b));
      const std::string what = "BC '" + std::string(name) + "' of " + zone(b);
      if (ptset != CGNS_ENUMV(PointRange) || npnts != 2)
        fail(what + " is given as " + cg_PointSetTypeName(ptset) + " (sdeu reads a PointRange on a block side)");
      f.call(cg_boco_gridlocation_read(f.fn(), B, Z, BC, &location), "reading the location of " + what);
      std::vector<cgsize_t> p(2 * cell_dim);
      std::vector<double> normals(std::size_t(normal_size) * phys_dim + 1);
      f.call(cg_boco_read(f.fn(), B, Z, BC, p.data(), normals.data()), "reading " + what);
      const std::string type_name = bc_type_name(type);
      if (type == CGNS_ENUMV(FamilySpecified)) type = family_bc(b, BC, name);
      BoundaryKind kind;
      if (!boundary_kind(type, &kind))
        fail(what + " has type " + bc_type_name(type) +
             (type_name != bc_type_name(type) ? " (through its family)" : "") +
             ", which sdeu cannot map (wall: BCWall, BCWallInviscid, BCWallViscous*; far field: BCFarfield, BCInflow*, "
             "BCOutflow*, BCExtrapolate; symmetry: BCSymmetryPlane)");
      // to a node range: vertex ranges as they are; face-centre ranges hold
      // the face index along their axis and cell indices along the side
      NodeRange r;
      for (int m = 0; m < cell_dim; ++m) r.begin[m] = int(p[m]) - 1, r.end[m] = int(p[cell_dim + m]) - 1;
      int face_axis = -1;
      if (location == CGNS_ENUMV(IFaceCenter)) face_axis = 0;
      else if (location == CGNS_ENUMV(JFaceCenter)) face_axis = 1;
      else if (location == CGNS_ENUMV(KFaceCenter)) face_axis = 2;
      else if (location != CGNS_ENUMV(Vertex))
        fail(what + " is located at " + cg_GridLocationName(location) + " (sdeu reads Vertex and I/J/KFaceCenter ranges)");
      if (face_axis >= cell_dim) fail(what + " is located at KFaceCenter in a 2D zone");
      if (face_axis >= 0)
        for (int m = 0; m < cell_dim; ++m) {
          if (m == face_axis) continue;
          if (r.begin[m] > r.end[m]) std::swap(r.begin[m], r.end[m]);
          r.end[m] += 1;
        }
      const BlockSide side = range_side(blk, r, cell_dim, "CGNS file '" + f.path() + "': " + what);
      BoundaryPatch patch;
      patch.block = b;
      patch.side = side;
      patch.kind = kind;
      int q = 0;
      for (int m = 0; m < cell_dim; ++m) {
        if (m == int(side) / 2) continue;
        patch.lo[q] = std::min(r.begin[m], r.end[m]);
        patch.hi[q] = std::max(r.begin[m], r.end[m]);
        ++q;
      }
      if (cell_dim == 2) patch.lo[1] = 0, patch.hi[1] = 1;
      patches.push_back(patch);
    }
  }

  void read_interfaces(int b, const std::vector<Block> &blocks, std::vector<OneToOne> &out) {
    const int Z = zid[b];
    int nconn = 0, nholes = 0, n1to1 = 0;
    f.call(cg_nconns(f.fn(), B, Z, &nconn), "counting the connectivity of " + zone(b));
    if (nconn > 0) {
      char name[33], donor[33];
      CGNS_ENUMT(GridLocation_t) location;
      CGNS_ENUMT(GridConnectivityType_t) type;
      CGNS_ENUMT(PointSetType_t) ptset, donor_ptset;
      CGNS_ENUMT(ZoneType_t) donor_type;
      CGNS_ENUMT(DataType_t) donor_data;
      cgsize_t npnts, ndonor;
      f.call(cg_conn_info(f.fn(), B, Z, 1, name, &location, &type, &ptset, &npnts, donor, &donor_type, &donor_ptset,
                          &donor_data, &ndonor),
             "reading connectivity 1 of " + zone(b));
      fail(zone(b) + " has GridConnectivity_t '" + name + "' (" + cg_GridConnectivityTypeName(type) + ", " +
           cg_PointSetTypeName(ptset) + "); sdeu reads only 1-to-1 interfaces (GridConnectivity1to1_t)");
    }
    f.call(cg_nholes(f.fn(), B, Z, &nholes), "counting the overset holes of " + zone(b));
    if (nholes > 0) fail(zone(b) + " has overset holes (OversetHoles_t), which sdeu does not support");
    f.call(cg_n1to1(f.fn(), B, Z, &n1to1), "counting the 1-to-1 interfaces of " + zone(b));
    for (int I = 1; I <= n1to1; ++I) {
      char name[33], donor[33];
      cgsize_t range[6], drange[6];
      int transform[3] = {0, 0, 0};
      f.call(cg_1to1_read(f.fn(), B, Z, I, name, donor, range, drange, transform),
             "reading 1-to-1 interface " + std::to_string(I) + " of " + zone(b));
      const std::string what = "1-to-1 interface '" + std::string(name) + "' of " + zone(b);
      float centre[3], angle[3], shift[3];
      if (cg_1to1_periodic_read(f.fn(), B, Z, I, centre, angle, shift) == CG_OK)
        fail(what + " is periodic (GridConnectivityProperty_t/Periodic), which sdeu does not support");
      OneToOne c;
      c.block = b;
      c.donor = block_of(donor);
      if (c.donor < 0) fail(what + " names donor zone '" + std::string(donor) + "', which the base does not have");
      std::vector<int> used(cell_dim, 0);
      for (int m = 0; m < cell_dim; ++m) {
        const int t = std::abs(transform[m]);
        if (t < 1 || t > cell_dim || used[t - 1]++)
          fail(what + " has Transform " + std::to_string(transform[0]) + "," + std::to_string(transform[1]) +
               (cell_dim == 3 ? "," + std::to_string(transform[2]) : "") + ", not a signed permutation of 1.." +
               std::to_string(cell_dim));
        c.transform[m] = transform[m];
        c.range.begin[m] = int(range[m]) - 1;
        c.range.end[m] = int(range[cell_dim + m]) - 1;
        c.donor_range.begin[m] = int(drange[m]) - 1;
        c.donor_range.end[m] = int(drange[cell_dim + m]) - 1;
      }
      if (cell_dim == 2) c.transform[2] = 0;
      const std::string where = "CGNS file '" + f.path() + "': " + what;
      c.side = range_side(blocks[c.block], c.range, cell_dim, where);
      range_side(blocks[c.donor], c.donor_range, cell_dim, where + " (donor range in zone '" + donor + "')");
      if (donor_node(c, c.range.end, cell_dim) != c.donor_range.end)
        fail(what + ": PointRangeDonor does not match PointRange under the Transform");
      out.push_back(c);
    }
  }
};

void require_file(const std::string &path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) throw std::runtime_error("CGNS file '" + path + "': cannot open it (no such file)");
  if (!S_ISREG(st.st_mode)) throw std::runtime_error("CGNS file '" + path + "': not a regular file");
}

} // namespace

Grid read_cgns(const std::string &path) {
  require_file(path);
  Reader r(path);
  Grid grid;
  grid.dim = r.cell_dim;
  for (int b = 0; b < int(r.zones.size()); ++b) grid.blocks.push_back(r.read_block(b));
  std::vector<OneToOne> interfaces;
  for (int b = 0; b < int(r.zones.size()); ++b) {
    r.read_bcs(b, grid.blocks[b], grid.patches);
    r.read_interfaces(b, grid.blocks, interfaces);
  }
  // without patches, build_connectivity would take the j-min faces for walls
  if (grid.patches.empty()) r.fail("it has no boundary conditions (ZoneBC_t); sdeu needs at least the walls");
  try {
    snap_interfaces(grid, interfaces);
    check_interfaces(grid, build_connectivity(grid), interfaces);
  } catch (const std::runtime_error &e) {
    r.fail(e.what());
  }
  return grid;
}

std::vector<CgnsSolution> read_cgns_solutions(const std::string &path) {
  require_file(path);
  Reader r(path);
  std::vector<CgnsSolution> out;
  std::vector<std::size_t> cells(r.zones.size());
  for (int b = 0; b < int(r.zones.size()); ++b) cells[b] = r.read_block(b).cell_count();
  std::size_t total = 0;
  for (std::size_t n : cells) total += n;
  int nsols = 0;
  r.f.call(cg_nsols(r.f.fn(), r.B, r.zid[0], &nsols), "counting the solutions of " + r.zone(0));
  for (int S = 1; S <= nsols; ++S) {
    char name[33];
    CGNS_ENUMT(GridLocation_t) location;
    r.f.call(cg_sol_info(r.f.fn(), r.B, r.zid[0], S, name, &location), "reading solution " + std::to_string(S));
    CgnsSolution sol;
    sol.name = name;
    if (location != CGNS_ENUMV(CellCenter)) r.fail("solution '" + sol.name + "' is not at CellCenter");
    int nfields = 0;
    r.f.call(cg_nfields(r.f.fn(), r.B, r.zid[0], S, &nfields), "counting the fields of solution " + sol.name);
    for (int F = 1; F <= nfields; ++F) {
      CGNS_ENUMT(DataType_t) type;
      CellField field;
      field.values.resize(total);
      r.f.call(cg_field_info(r.f.fn(), r.B, r.zid[0], S, F, &type, name), "reading the fields of solution " + sol.name);
      field.name = name;
      std::size_t first = 0;
      for (int b = 0; b < int(r.zones.size()); ++b) {
        const int Z = r.zid[b];
        // the solution of the same name in every zone
        int nz = 0, Sz = 0;
        r.f.call(cg_nsols(r.f.fn(), r.B, Z, &nz), "counting the solutions of " + r.zone(b));
        for (int s = 1; s <= nz && !Sz; ++s) {
          char zname[33];
          CGNS_ENUMT(GridLocation_t) zl;
          r.f.call(cg_sol_info(r.f.fn(), r.B, Z, s, zname, &zl), "reading the solutions of " + r.zone(b));
          if (sol.name == zname) Sz = s;
        }
        if (!Sz) r.fail(r.zone(b) + " has no solution '" + sol.name + "'");
        char zn[33];
        cgsize_t size[9];
        r.f.call(cg_zone_read(r.f.fn(), r.B, Z, zn, size), "reading " + r.zone(b));
        const int cd = r.cell_dim;
        const cgsize_t rmin[3] = {1, 1, 1}, rmax[3] = {size[cd], size[cd + 1], cd == 3 ? size[cd + 2] : 1};
        r.f.call(cg_field_read(r.f.fn(), r.B, Z, Sz, field.name.c_str(), CGNS_ENUMV(RealDouble), rmin, rmax,
                               field.values.data() + first),
                 "reading field " + field.name + " of solution " + sol.name + " of " + r.zone(b));
        first += cells[b];
      }
      sol.fields.push_back(std::move(field));
    }
    out.push_back(std::move(sol));
  }
  return out;
}

} // namespace sdeu
