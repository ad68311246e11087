// CGNS grid and solution files (io/cgns.hpp): round trips of a 2D C-grid and
// a 3D two-block grid (coordinates bit for bit, the same boundary faces and
// interfaces); a C-grid split into two blocks whose second block has its index
// directions permuted and reversed, read back with its 1-to-1 interfaces,
// gives the single block's faces and residual; a file from another writer
// (single precision, direct BC types, face-centre ranges) is snapped onto
// matching interfaces; solutions round trip; the first-harmonic c_p is the
// derivative of p(q); bad files give messages naming file and problem.
#include <gtest/gtest.h>

#include <cgnslib.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <functional>
#include <random>

#include "io/cgns.hpp"
#include "io/cgns_fields.hpp"
#include "mesh/block_faces.hpp"
#include "mesh/connectivity.hpp"
#include "mesh/geometry.hpp"
#include "mesh/grid_factory.hpp"
#include "physics/flow_conditions.hpp"
#include "physics/residual.hpp"

using namespace sdeu;

namespace {

std::string temp_path(const std::string &name) {
  return ::testing::TempDir() + "sdeu_cgns_" + std::to_string(::getpid()) + "_" + name;
}

template <class F> std::string error_of(F f) {
  try {
    f();
  } catch (const std::runtime_error &e) {
    return e.what();
  }
  return "";
}

bool same_bits(const Grid &a, const Grid &b) {
  if (a.dim != b.dim || a.blocks.size() != b.blocks.size()) return false;
  for (std::size_t n = 0; n < a.blocks.size(); ++n) {
    const Block &p = a.blocks[n], &q = b.blocks[n];
    if (p.ni != q.ni || p.nj != q.nj || p.nk != q.nk) return false;
    if (std::memcmp(p.x.data(), q.x.data(), 8 * p.x.size()) || std::memcmp(p.y.data(), q.y.data(), 8 * p.y.size()) ||
        std::memcmp(p.z.data(), q.z.data(), 8 * p.z.size()))
      return false;
  }
  return true;
}

// Same faces, cells, stencils and boundary kinds, in the same order.
void expect_same_connectivity(const Connectivity &a, const Connectivity &b) {
  ASSERT_EQ(a.faces.size(), b.faces.size());
  EXPECT_EQ(a.interior_faces, b.interior_faces);
  std::size_t differ = 0;
  for (std::size_t f = 0; f < a.faces.size(); ++f)
    differ += a.faces[f].cell != b.faces[f].cell || a.faces[f].node != b.faces[f].node ||
              a.faces[f].boundary != b.faces[f].boundary;
  EXPECT_EQ(differ, 0u);
}

Grid cgrid(int ni, int nwake, int nj) {
  GridSpec s;
  s.ni = ni;
  s.ni_wake = nwake;
  s.nj = nj;
  return make_grid(s);
}

// the two-block H-grid of the parabolic arc
GridSpec hgrid_spec(int ni, int ni_airfoil, int nj) {
  GridSpec s;
  s.airfoil = "parabolic:0.03";
  s.ni = ni;
  s.ni_airfoil = ni_airfoil;
  s.nj = nj;
  return s;
}

std::array<int, 2> tangential(int a) { return a == 0 ? std::array<int, 2>{1, 2} : a == 1 ? std::array<int, 2>{0, 2} : std::array<int, 2>{0, 1}; }

// Index directions permuted and reversed: new index m runs along old index
// |T[m]| − 1, backwards if T[m] < 0 (a proper rotation keeps cells right-handed).
Block permuted(const Block &b, int dim, const std::array<int, 3> &T) {
  const std::array<int, 3> n_old{b.ni + 1, b.nj + 1, b.nk + 1};
  std::array<int, 3> n{1, 1, 1};
  for (int m = 0; m < dim; ++m) n[m] = n_old[std::abs(T[m]) - 1];
  Block p;
  p.name = b.name + "_permuted";
  p.resize(n[0] - 1, n[1] - 1, dim == 3 ? n[2] - 1 : 0);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const int v[3] = {i, j, k};
        int o[3] = {0, 0, 0};
        for (int m = 0; m < dim; ++m) {
          const int a = std::abs(T[m]) - 1;
          o[a] = T[m] > 0 ? v[m] : n_old[a] - 1 - v[m];
        }
        const std::size_t src = b.node(o[0], o[1], o[2]), dst = p.node(i, j, k);
        p.x[dst] = b.x[src];
        p.y[dst] = b.y[src];
        p.z[dst] = b.z[src];
      }
  return p;
}

// The new index (cells) of old cell c under permuted()
std::array<int, 3> permuted_cell(const Block &old, int dim, const std::array<int, 3> &T, const std::array<int, 3> &c) {
  const std::array<int, 3> nc{old.ni, old.nj, std::max(old.nk, 1)};
  std::array<int, 3> r{0, 0, 0};
  for (int m = 0; m < dim; ++m) {
    const int a = std::abs(T[m]) - 1;
    r[m] = T[m] > 0 ? c[a] : nc[a] - 1 - c[a];
  }
  return r;
}

BoundaryPatch permuted_patch(const BoundaryPatch &p, const Block &old, int dim, const std::array<int, 3> &T, int block) {
  const std::array<int, 3> nc{old.ni, old.nj, std::max(old.nk, 1)};
  const int a = int(p.side) / 2;
  int m_new = 0;
  for (int m = 0; m < dim; ++m)
    if (std::abs(T[m]) - 1 == a) m_new = m;
  BoundaryPatch q = p;
  q.block = block;
  q.side = BlockSide(2 * m_new + ((T[m_new] > 0) == bool(int(p.side) & 1) ? 1 : 0));
  const auto ta = tangential(a), tn = tangential(m_new);
  for (int r = 0; r < dim - 1; ++r) {
    const int o = std::abs(T[tn[r]]) - 1, src = ta[0] == o ? 0 : 1;
    q.lo[r] = T[tn[r]] > 0 ? p.lo[src] : nc[o] - p.hi[src];
    q.hi[r] = T[tn[r]] > 0 ? p.hi[src] : nc[o] - p.lo[src];
  }
  if (dim == 2) q.lo[1] = 0, q.hi[1] = 1;
  return q;
}

// Block 0 of g split at i = cut into blocks 0 and 1; block 1 permuted by T.
// Patches clipped to the parts and carried along. Returns the cell map:
// global cell of g -> global cell of the split grid.
Grid split_and_permute(const Grid &g, int cut, const std::array<int, 3> &T, std::vector<int> *cell_map) {
  const Block &b = g.blocks[0];
  const int dim = g.dim, nk = std::max(b.nk, 1);
  Block parts[2];
  for (int part = 0; part < 2; ++part) {
    const int i0 = part ? cut : 0, ni = part ? b.ni - cut : cut;
    Block &p = parts[part];
    p.name = part ? "aft" : "fore";
    p.resize(ni, b.nj, b.nk);
    for (int k = 0; k <= b.nk; ++k)
      for (int j = 0; j <= b.nj; ++j)
        for (int i = 0; i <= ni; ++i) {
          p.x[p.node(i, j, k)] = b.x[b.node(i0 + i, j, k)];
          p.y[p.node(i, j, k)] = b.y[b.node(i0 + i, j, k)];
          p.z[p.node(i, j, k)] = b.z[b.node(i0 + i, j, k)];
        }
  }
  Grid s;
  s.dim = dim;
  s.blocks = {parts[0], permuted(parts[1], dim, T)};
  for (const BoundaryPatch &p : g.patches) {
    // clip a patch of block 0 to each part (i is a tangential index of j/k sides only)
    if (p.side == BlockSide::IMin || p.side == BlockSide::IMax) {
      if (p.side == BlockSide::IMin) s.patches.push_back(p);
      else s.patches.push_back(permuted_patch(p, parts[1], dim, T, 1)), s.patches.back().block = 1;
      continue;
    }
    BoundaryPatch f = p, a = p;
    f.hi[0] = std::min(p.hi[0], cut);
    a.lo[0] = std::max(p.lo[0], cut) - cut;
    a.hi[0] = p.hi[0] - cut;
    if (f.lo[0] < f.hi[0]) s.patches.push_back(f);
    if (a.lo[0] < a.hi[0]) s.patches.push_back(permuted_patch(a, parts[1], dim, T, 1));
  }
  cell_map->clear();
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < b.nj; ++j)
      for (int i = 0; i < b.ni; ++i) {
        if (i < cut) {
          cell_map->push_back(i + cut * (j + b.nj * k));
          continue;
        }
        const auto c = permuted_cell(parts[1], dim, T, {i - cut, j, k});
        const Block &q = s.blocks[1];
        cell_map->push_back(int(parts[0].cell_count()) + c[0] + q.ni * (c[1] + q.nj * c[2]));
      }
  return s;
}

// The residual of a smooth non-uniform state (free stream times 1 + 5 % waves)
template <int D> std::vector<double> residual_of(const Grid &g, const std::vector<int> *cell_map, std::size_t cells) {
  const Connectivity conn = build_connectivity(g);
  const auto X = gather_coordinates(g);
  const auto geo = compute_geometry(conn, X.data());
  FlowSpec flow;
  flow.mach = 0.7;
  flow.alpha_deg = 2.0;
  // the default limiter scale K: the van Albada ε of a face comes from the
  // mean volume of its two cells (set_limiter_scale), so reversing a block's
  // index, which swaps L and R, leaves the scheme unchanged
  const Scheme<D> s = make_scheme<D>(flow, conn, X);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  std::vector<double> q(conn.cells * (D + 2)), R(q.size());
  // the same state cell for cell: drawn in the single block's order
  for (std::size_t c = 0; c < cells; ++c) {
    const std::size_t to = cell_map ? std::size_t((*cell_map)[c]) : c;
    for (int m = 0; m < D + 2; ++m) q[(D + 2) * to + m] = s.q_inf[m] + u(rng) * (m == 0 || m == D + 1 ? 1.0 : 0.5);
  }
  residual<D>(conn, s, geo, q.data(), R.data());
  std::vector<double> out(R.size());
  for (std::size_t c = 0; c < cells; ++c) {
    const std::size_t from = cell_map ? std::size_t((*cell_map)[c]) : c;
    for (int m = 0; m < D + 2; ++m) out[(D + 2) * c + m] = R[(D + 2) * from + m];
  }
  return out;
}

template <int D> void expect_split_matches(const Grid &one, const std::array<int, 3> &T, const std::string &file) {
  std::vector<int> map;
  const Grid split = split_and_permute(one, one.blocks[0].ni / 2, T, &map);
  write_cgns(split, {}, file);
  const Grid back = read_cgns(file);
  EXPECT_TRUE(same_bits(split, back));
  const Connectivity c1 = build_connectivity(one), c2 = build_connectivity(back);
  EXPECT_EQ(c2.interior_faces, c1.interior_faces);
  EXPECT_EQ(c2.faces.size(), c1.faces.size());
  const BlockFaces bf = block_faces(back, c2);
  EXPECT_GE(bf.interfaces.size(), 4u); // the cut both ways, the wake cut both ways
  const auto R1 = residual_of<D>(one, nullptr, c1.cells), R2 = residual_of<D>(back, &map, c1.cells);
  double scale = 0.0, diff = 0.0;
  for (std::size_t n = 0; n < R1.size(); ++n) {
    scale = std::max(scale, std::abs(R1[n]));
    diff = std::max(diff, std::abs(R1[n] - R2[n]));
  }
  std::cout << "  " << D << "D split and permuted: max |R| " << scale << ", max |R_split - R_single| " << diff << "\n";
  EXPECT_GT(scale, 1e-3); // the state is not a free stream
  EXPECT_LT(diff, 1e-13 * scale);
  std::remove(file.c_str());
}

} // namespace

TEST(Cgns, RoundTrip2DCGrid) {
  const Grid g = cgrid(60, 10, 12);
  const std::string file = temp_path("c.cgns");
  write_cgns(g, {}, file);
  const Grid back = read_cgns(file);
  EXPECT_TRUE(same_bits(g, back));
  EXPECT_EQ(back.blocks[0].name, g.blocks[0].name);
  expect_same_connectivity(build_connectivity(g), build_connectivity(back));
  // the wake cut is written as a 1-to-1 interface of block 0 with itself, both ways
  const BlockFaces bf = block_faces(back, build_connectivity(back));
  ASSERT_EQ(bf.interfaces.size(), 2u);
  EXPECT_EQ(bf.interfaces[0].donor, 0);
  EXPECT_EQ(bf.interfaces[0].transform[0], -1);
  EXPECT_EQ(bf.interfaces[0].transform[1], -2);
  std::remove(file.c_str());
}

TEST(Cgns, RoundTrip3DTwoBlocks) {
  GridSpec s = hgrid_spec(30, 16, 8);
  s.extrude = 0.5;
  const Grid g = make_grid(s);
  ASSERT_EQ(g.blocks.size(), 2u);
  const std::string file = temp_path("h3.cgns");
  write_cgns(g, {}, file);
  const Grid back = read_cgns(file);
  EXPECT_TRUE(same_bits(g, back));
  const Connectivity a = build_connectivity(g), b = build_connectivity(back);
  expect_same_connectivity(a, b);
  std::size_t sym = 0, wall = 0;
  for (std::size_t f = b.interior_faces; f < b.faces.size(); ++f)
    sym += b.faces[f].boundary == int(BoundaryKind::Symmetry), wall += b.faces[f].boundary == int(BoundaryKind::Wall);
  EXPECT_EQ(sym, 2 * g.cell_count());
  EXPECT_EQ(wall, 2u * 16);
  // the upper wall rewritten as another writer may give it: BCWall on a
  // JFaceCenter range (face j = 1, cells i and k)
  int fn, nz, Z = 0, nbc, BC;
  ASSERT_EQ(cg_open(file.c_str(), CG_MODE_MODIFY, &fn), CG_OK);
  cg_nzones(fn, 1, &nz);
  for (int z = 1; z <= nz; ++z) {
    char name[33];
    cgsize_t size[9];
    cg_zone_read(fn, 1, z, name, size);
    if (std::string(name) == g.blocks[0].name) Z = z;
  }
  ASSERT_GT(Z, 0);
  ASSERT_EQ(cg_goto(fn, 1, "Zone_t", Z, "ZoneBC_t", 1, "end"), CG_OK);
  ASSERT_EQ(cg_delete_node("Wall1"), CG_OK);
  BoundaryPatch w;
  for (const BoundaryPatch &q : g.patches)
    if (q.block == 0 && q.kind == BoundaryKind::Wall) w = q;
  ASSERT_EQ(w.side, BlockSide::JMin);
  cgsize_t p[6] = {w.lo[0] + 1, 1, 1, w.hi[0], 1, 1};
  ASSERT_EQ(cg_boco_write(fn, 1, Z, "airfoil", CGNS_ENUMV(BCWall), CGNS_ENUMV(PointRange), 2, p, &BC), CG_OK);
  ASSERT_EQ(cg_boco_gridlocation_write(fn, 1, Z, BC, CGNS_ENUMV(JFaceCenter)), CG_OK);
  cg_nbocos(fn, 1, Z, &nbc);
  ASSERT_EQ(cg_close(fn), CG_OK);
  expect_same_connectivity(a, build_connectivity(read_cgns(file)));
  std::remove(file.c_str());
}

TEST(Cgns, SplitPermutedCGridGivesTheSingleBlockResidual2D) {
  // new i along old j, new j along old i reversed
  expect_split_matches<2>(cgrid(56, 8, 10), {2, -1, 0}, temp_path("split2.cgns"));
}

TEST(Cgns, SplitPermutedCGridGivesTheSingleBlockResidual3D) {
  GridSpec s;
  s.ni = 56;
  s.ni_wake = 8;
  s.nj = 10;
  s.extrude = 0.3;
  // new i along old k, new j along old i reversed, new k along old j reversed
  expect_split_matches<3>(make_grid(s), {3, -1, -2}, temp_path("split3.cgns"));
}

TEST(Cgns, SolutionsRoundTrip) {
  const Grid g = cgrid(60, 10, 12);
  const std::size_t cells = g.cell_count();
  std::vector<double> q(4 * cells);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.9, 1.1);
  for (std::size_t c = 0; c < cells; ++c) q[4 * c] = u(rng), q[4 * c + 1] = 0.5 * u(rng), q[4 * c + 2] = 0.1, q[4 * c + 3] = 2.0 * u(rng);
  const std::string file = temp_path("sol.cgns");
  const CgnsSolution mean = mean_flow_solution<2>("FlowSolution", q, Gas{}, 1.0 / 1.4, 0.245);
  write_cgns(g, {mean}, file);
  const auto back = read_cgns_solutions(file);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].name, "FlowSolution");
  ASSERT_EQ(back[0].fields.size(), 7u);
  const char *want[7] = {"Density", "MomentumX", "MomentumY", "EnergyStagnationDensity", "Pressure", "Mach", "CoefPressure"};
  for (int n = 0; n < 7; ++n) {
    EXPECT_EQ(back[0].fields[n].name, want[n]);
    EXPECT_EQ(back[0].fields[n].values, mean.fields[n].values);
  }
  // an invalid solution name leaves the earlier file as it was
  CgnsSolution bad = mean;
  bad.name = "";
  EXPECT_NE(error_of([&] { write_cgns(g, {bad}, file); }).find("1 to 32 characters"), std::string::npos);
  EXPECT_EQ(read_cgns_solutions(file).size(), 1u);
  std::remove(file.c_str());
}

// c̃_p of perturbation_solutions against central differences of p(q)
TEST(Cgns, PerturbationPressureIsTheDerivativeOfPressure) {
  const Gas gas;
  std::vector<double> qbar = {1.1, 0.6, -0.05, 0.1, 2.3};
  std::vector<std::complex<double>> dq = {{0.3, -0.2}, {0.1, 0.4}, {-0.2, 0.05}, {0.07, 0.0}, {0.5, -0.3}};
  const double qd = 0.3;
  const auto sols = perturbation_solutions<3>("pitch_k0.1", dq, qbar, gas, qd);
  ASSERT_EQ(sols.size(), 2u);
  EXPECT_EQ(sols[0].name, "pitch_k0.1_Re");
  EXPECT_EQ(sols[1].name, "pitch_k0.1_Im");
  const double h = 1e-6;
  for (int part = 0; part < 2; ++part) {
    State<double, 3> a, b;
    for (int m = 0; m < 5; ++m) {
      const double d = part ? dq[m].imag() : dq[m].real();
      a[m] = qbar[m] + h * d;
      b[m] = qbar[m] - h * d;
    }
    const double fd = (pressure<3>(a, gas) - pressure<3>(b, gas)) / (2 * h) / qd;
    EXPECT_NEAR(sols[part].fields[5].values[0], fd, 1e-9 * std::abs(fd));
    EXPECT_EQ(sols[part].fields[5].name, "CoefPressure");
  }
}

// A file as another generator writes it: single precision, BC types given
// directly (BCWallViscous, BCFarfield, BCExtrapolate),
// a 2D base in 3D space (CoordinateZ constant), and the H-grid's two blocks
// (lower: i reversed) whose interface nodes differ by a few float ulps in x.
// Read, the interface is snapped and matched as in the generated grid.
TEST(Cgns, ForeignFileSinglePrecisionIsSnapped) {
  const Grid g = make_grid(hgrid_spec(24, 12, 6));
  const int ni = g.blocks[0].ni, nj = g.blocks[0].nj, ile = g.patches[0].lo[0], ite = g.patches[0].hi[0];
  const std::string file = temp_path("foreign.cgns");
  int fn, B, Z, C, BC, I;
  ASSERT_EQ(cg_open(file.c_str(), CG_MODE_WRITE, &fn), CG_OK);
  ASSERT_EQ(cg_base_write(fn, "Foreign", 2, 3, &B), CG_OK);
  for (int b = 0; b < 2; ++b) {
    const Block &blk = g.blocks[b];
    cgsize_t size[6] = {ni + 1, nj + 1, ni, nj, 0, 0};
    ASSERT_EQ(cg_zone_write(fn, B, b ? "lower" : "upper", size, CGNS_ENUMV(Structured), &Z), CG_OK);
    std::vector<float> x(blk.x.begin(), blk.x.end()), y(blk.y.begin(), blk.y.end()), z(blk.node_count(), 0.5f);
    // the lower block's copies of the interface nodes, nudged by two ulps
    if (b == 1)
      for (int i = 0; i <= ni; ++i)
        if (i <= ni - ite || i >= ni - ile) x[blk.node(i, 0)] = std::nextafter(std::nextafter(x[blk.node(i, 0)], 1e9f), 1e9f);
    ASSERT_EQ(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealSingle), "CoordinateX", x.data(), &C), CG_OK);
    ASSERT_EQ(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealSingle), "CoordinateY", y.data(), &C), CG_OK);
    ASSERT_EQ(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealSingle), "CoordinateZ", z.data(), &C), CG_OK);
    const BoundaryPatch &w = g.patches[b];
    cgsize_t wall[4] = {w.lo[0] + 1, 1, w.hi[0] + 1, 1};
    ASSERT_EQ(cg_boco_write(fn, B, Z, "airfoil", CGNS_ENUMV(BCWallViscous), CGNS_ENUMV(PointRange), 2, wall, &BC), CG_OK);
    cgsize_t top[4] = {1, nj + 1, ni + 1, nj + 1}, in[4] = {1, 1, 1, nj + 1}, out[4] = {ni + 1, 1, ni + 1, nj + 1};
    ASSERT_EQ(cg_boco_write(fn, B, Z, "top", CGNS_ENUMV(BCFarfield), CGNS_ENUMV(PointRange), 2, top, &BC), CG_OK);
    ASSERT_EQ(cg_boco_write(fn, B, Z, "imin", CGNS_ENUMV(BCExtrapolate), CGNS_ENUMV(PointRange), 2, in, &BC), CG_OK);
    ASSERT_EQ(cg_boco_write(fn, B, Z, "imax", CGNS_ENUMV(BCExtrapolate), CGNS_ENUMV(PointRange), 2, out, &BC), CG_OK);
    // upper node i is lower node ni − i along j = 0 ahead of and behind the airfoil
    int transform[2] = {-1, -2};
    const int a0 = b ? ni - ile : 0, a1 = b ? ni : ile, c0 = b ? 0 : ite, c1 = b ? ni - ite : ni;
    cgsize_t r1[4] = {a0 + 1, 1, a1 + 1, 1}, d1[4] = {ni - a0 + 1, 1, ni - a1 + 1, 1};
    cgsize_t r2[4] = {c0 + 1, 1, c1 + 1, 1}, d2[4] = {ni - c0 + 1, 1, ni - c1 + 1, 1};
    const char *donor = b ? "upper" : "lower";
    ASSERT_EQ(cg_1to1_write(fn, B, Z, "ahead", donor, b ? r2 : r1, b ? d2 : d1, transform, &I), CG_OK);
    ASSERT_EQ(cg_1to1_write(fn, B, Z, "behind", donor, b ? r1 : r2, b ? d1 : d2, transform, &I), CG_OK);
  }
  ASSERT_EQ(cg_close(fn), CG_OK);
  const Grid back = read_cgns(file);
  ASSERT_EQ(back.dim, 2);
  // no Ordinal_t: the library's order, by name
  EXPECT_EQ(back.blocks[0].name, "lower");
  EXPECT_EQ(back.blocks[1].name, "upper");
  // snapped: the upper block's interface nodes take the lower block's (block 0)
  std::size_t moved = 0;
  const Block &lo = back.blocks[0], &up = back.blocks[1];
  for (int i = 0; i <= ni; ++i) {
    if (i > ni - ite && i < ni - ile) continue;
    EXPECT_EQ(up.x[up.node(ni - i, 0)], lo.x[lo.node(i, 0)]);
    moved += up.x[up.node(ni - i, 0)] != double(float(g.blocks[0].x[g.blocks[0].node(ni - i, 0)]));
  }
  EXPECT_EQ(moved, std::size_t(ni - ite + 1 + ile + 1));
  const Connectivity c0 = build_connectivity(g), c1 = build_connectivity(back);
  EXPECT_EQ(c1.interior_faces, c0.interior_faces);
  std::size_t wall = 0;
  for (std::size_t f = c1.interior_faces; f < c1.faces.size(); ++f) wall += c1.faces[f].boundary == int(BoundaryKind::Wall);
  EXPECT_EQ(wall, 24u);
  std::remove(file.c_str());
}

TEST(Cgns, BadFilesGiveMessages) {
  const std::string missing = temp_path("missing.cgns");
  EXPECT_NE(error_of([&] { read_cgns(missing); }).find("'" + missing + "': cannot open it (no such file)"), std::string::npos);
  const std::string garbage = temp_path("garbage.cgns");
  std::ofstream(garbage) << "this is not a CGNS file\n";
  const std::string e1 = error_of([&] { read_cgns(garbage); });
  EXPECT_NE(e1.find("'" + garbage + "': cannot read it as CGNS"), std::string::npos) << e1;
  // a truncated file: the first half of a good one
  const std::string good = temp_path("good.cgns"), cut = temp_path("truncated.cgns");
  write_cgns(cgrid(60, 10, 12), {}, good);
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const std::string e2 = error_of([&] { read_cgns(cut); });
  EXPECT_NE(e2.find("'" + cut + "'"), std::string::npos) << e2;
  EXPECT_FALSE(e2.empty());
  std::cout << "  garbage: " << e1 << "\n  truncated: " << e2 << "\n";
  for (const auto &f : {garbage, good, cut}) std::remove(f.c_str());
}

// Unsupported content is refused by name.
TEST(Cgns, UnsupportedContentIsNamed) {
  Grid g = cgrid(60, 10, 12);
  g.blocks[0].name = "C";
  const std::string file = temp_path("edit.cgns");
  auto edit = [&](const std::function<void(int fn)> &change) {
    write_cgns(g, {}, file);
    int fn;
    ASSERT_EQ(cg_open(file.c_str(), CG_MODE_MODIFY, &fn), CG_OK);
    change(fn);
    ASSERT_EQ(cg_close(fn), CG_OK);
  };
  int n;
  edit([&](int fn) {
    cgsize_t p[4] = {1, 13, 61, 13};
    cg_boco_write(fn, 1, 1, "tunnel", CGNS_ENUMV(BCTunnelInflow), CGNS_ENUMV(PointRange), 2, p, &n);
  });
  EXPECT_NE(error_of([&] { read_cgns(file); }).find("BC 'tunnel' of zone 'C' has type BCTunnelInflow"), std::string::npos);
  edit([&](int fn) {
    cgsize_t size[3] = {4, 1, 0};
    cg_zone_write(fn, 1, "tets", size, CGNS_ENUMV(Unstructured), &n);
  });
  EXPECT_NE(error_of([&] { read_cgns(file); }).find("zone 'tets' is Unstructured"), std::string::npos);
  edit([&](int fn) {
    cgsize_t p[2] = {1, 2};
    cg_boco_write(fn, 1, 1, "points", CGNS_ENUMV(BCWall), CGNS_ENUMV(PointList), 1, p, &n);
  });
  EXPECT_NE(error_of([&] { read_cgns(file); }).find("BC 'points' of zone 'C' is given as PointList"), std::string::npos);
  edit([&](int fn) {
    cgsize_t p[4] = {1, 13, 61, 13};
    cg_boco_write(fn, 1, 1, "lost", CGNS_ENUMV(FamilySpecified), CGNS_ENUMV(PointRange), 2, p, &n);
    cg_goto(fn, 1, "Zone_t", 1, "ZoneBC_t", 1, "BC_t", n, "end");
    cg_famname_write("Nowhere");
  });
  EXPECT_NE(error_of([&] { read_cgns(file); }).find("BC 'lost' of zone 'C' names family 'Nowhere', which the base does not have"),
            std::string::npos);
  edit([&](int fn) {
    cgsize_t p[4] = {1, 1, 2, 2}, d[4] = {5, 5, 6, 6};
    cg_conn_write(fn, 1, 1, "chimera", CGNS_ENUMV(Vertex), CGNS_ENUMV(Overset), CGNS_ENUMV(PointRange), 2, p, "C",
                  CGNS_ENUMV(Structured), CGNS_ENUMV(PointListDonor), CGNS_ENUMV(Integer), 2, d, &n);
  });
  const std::string e0 = error_of([&] { read_cgns(file); });
  EXPECT_NE(e0.find("zone 'C' has GridConnectivity_t 'chimera' (Overset"), std::string::npos) << e0;
  // a 1-to-1 record pairing nodes that lie apart: the wake cut's first faces with themselves reversed
  edit([&](int fn) {
    cgsize_t r[4] = {1, 1, 3, 1}, d[4] = {3, 1, 1, 1};
    int t[2] = {-1, -2};
    cg_1to1_write(fn, 1, 1, "wrong", "C", r, d, t, &n);
  });
  const std::string e1 = error_of([&] { read_cgns(file); });
  EXPECT_NE(e1.find("CGNS file '" + file + "': 1-to-1 interface of block 0 ('C') with block 0 ('C'): node (0,0) and donor node (2,0) are"),
            std::string::npos) << e1;
  // the wake cut as written, but a BC also covering two of its faces: the
  // connectivity does not pair them
  edit([&](int fn) {
    cgsize_t p[4] = {1, 1, 3, 1};
    cg_boco_write(fn, 1, 1, "over", CGNS_ENUMV(BCFarfield), CGNS_ENUMV(PointRange), 2, p, &n);
  });
  const std::string e2 = error_of([&] { read_cgns(file); });
  EXPECT_NE(e2.find("1-to-1 interface of block 0 ('C') (side jmin) with block 0 ('C'): face (0,0)"),
            std::string::npos) << e2;
  std::cout << "  " << e1 << "\n  " << e2 << "\n";
  std::remove(file.c_str());
}

// Rind planes (ghost layers stored with the coordinates) are refused by name.
TEST(Cgns, RindIsRefused) {
  const std::string file = temp_path("rind.cgns");
  int fn, B, Z, G, C, BC;
  ASSERT_EQ(cg_open(file.c_str(), CG_MODE_WRITE, &fn), CG_OK);
  ASSERT_EQ(cg_base_write(fn, "Base", 2, 2, &B), CG_OK);
  cgsize_t size[6] = {3, 3, 2, 2, 0, 0};
  ASSERT_EQ(cg_zone_write(fn, B, "ghosted", size, CGNS_ENUMV(Structured), &Z), CG_OK);
  ASSERT_EQ(cg_grid_write(fn, B, Z, "GridCoordinates", &G), CG_OK);
  ASSERT_EQ(cg_goto(fn, B, "Zone_t", Z, "GridCoordinates_t", G, "end"), CG_OK);
  const int rind[4] = {1, 1, 0, 0};
  ASSERT_EQ(cg_rind_write(rind), CG_OK) << cg_get_error();
  std::vector<double> x(15), y(15);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 5; ++i) x[i + 5 * j] = i - 1.0, y[i + 5 * j] = j;
  ASSERT_EQ(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), "CoordinateX", x.data(), &C), CG_OK) << cg_get_error();
  ASSERT_EQ(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), "CoordinateY", y.data(), &C), CG_OK);
  cgsize_t p[4] = {1, 1, 3, 1};
  ASSERT_EQ(cg_boco_write(fn, B, Z, "wall", CGNS_ENUMV(BCWall), CGNS_ENUMV(PointRange), 2, p, &BC), CG_OK);
  ASSERT_EQ(cg_close(fn), CG_OK);
  const std::string e = error_of([&] { read_cgns(file); });
  EXPECT_NE(e.find("zone 'ghosted': GridCoordinates has rind planes"), std::string::npos) << e;
  std::remove(file.c_str());
}
