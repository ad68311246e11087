// Tests of the output files: ParaView VTK (.vts per block + .vtm index), the
// steady-state file (exact round trip, refusal of truncated / malformed / NaN
// files, grid signature) and CSV tables. Grids are small Cartesian 2-block
// grids made here.
#include "io/csv.hpp"
#include "io/state_file.hpp"
#include "io/vtk.hpp"
#include "mesh/grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

using namespace sdeu;

namespace {

std::string temp_path(const std::string &name) {
  return ::testing::TempDir() + "sdeu_output_" + std::to_string(::getpid()) + "_" + name;
}

std::string read_text(const std::string &path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_text(const std::string &path, const std::string &text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Two Cartesian blocks side by side: [0,1] x [0,1] and [1,2.5] x [0,1] (2D),
// or extruded over [0,0.5] in z (3D).
Grid two_block_grid(int dim, int ni0 = 3, int ni1 = 2, int nj = 4, int nk = 2) {
  Grid g;
  g.dim = dim;
  const int kk = dim == 3 ? nk : 0;
  const double x0[2] = {0.0, 1.0}, x1[2] = {1.0, 2.5};
  const int nis[2] = {ni0, ni1};
  for (int n = 0; n < 2; ++n) {
    Block b;
    b.name = "blk" + std::to_string(n);
    b.resize(nis[n], nj, kk);
    for (int k = 0; k <= kk; ++k)
      for (int j = 0; j <= nj; ++j)
        for (int i = 0; i <= nis[n]; ++i) {
          const std::size_t p = b.node(i, j, k);
          b.x[p] = x0[n] + (x1[n] - x0[n]) * i / nis[n];
          b.y[p] = double(j) / nj;
          b.z[p] = dim == 3 ? 0.5 * k / kk : 0.0;
        }
    g.blocks.push_back(b);
  }
  return g;
}

// The XML part of a .vts file: everything before the appended data's '_'
std::string xml_part(const std::string &file) {
  const auto at = file.find("<AppendedData encoding=\"raw\">");
  EXPECT_NE(at, std::string::npos);
  return at == std::string::npos ? file : file.substr(0, file.find('_', at));
}

// The values of the DataArray whose opening tag starts at `tag` (format
// "appended", raw encoding: at the '_' marker + offset, a UInt64 byte count,
// then the Float64 values), read back byte for byte
std::vector<double> appended_values(const std::string &file, std::size_t tag) {
  const auto tag_end = file.find('>', tag);
  const std::string open = file.substr(tag, tag_end - tag);
  EXPECT_NE(open.find("format=\"appended\""), std::string::npos) << open;
  const auto off = open.find("offset=\"");
  EXPECT_NE(off, std::string::npos) << open;
  if (off == std::string::npos) return {};
  const std::size_t offset = std::stoull(open.substr(off + 8));
  const auto marker = file.find('_', file.find("<AppendedData encoding=\"raw\">"));
  std::uint64_t bytes = 0;
  EXPECT_LE(marker + 1 + offset + sizeof bytes, file.size());
  std::memcpy(&bytes, file.data() + marker + 1 + offset, sizeof bytes);
  EXPECT_EQ(bytes % sizeof(double), 0u);
  EXPECT_LE(marker + 1 + offset + sizeof bytes + bytes, file.size());
  std::vector<double> v(bytes / sizeof(double));
  std::memcpy(v.data(), file.data() + marker + 1 + offset + sizeof bytes, bytes);
  return v;
}

// The values of <DataArray ... Name="name" ...>
std::vector<double> data_array(const std::string &file, const std::string &name) {
  const auto at = xml_part(file).find("Name=\"" + name + "\"");
  EXPECT_NE(at, std::string::npos) << name;
  if (at == std::string::npos) return {};
  return appended_values(file, file.rfind("<DataArray", at));
}

std::vector<CellField> fields_for(const Grid &g) {
  const std::size_t n = g.cell_count();
  CellField rho{"density", 1, {}}, vel{"velocity", 3, {}};
  for (std::size_t c = 0; c < n; ++c) {
    rho.values.push_back(1.0 + 0.01 * c);
    for (int d = 0; d < 3; ++d) vel.values.push_back(c + 0.1 * d);
  }
  return {rho, vel};
}

template <class F> std::string error_of(F f) {
  try {
    f();
  } catch (const std::runtime_error &e) {
    return e.what();
  }
  return "<no exception>";
}

} // namespace

TEST(Vtk, TwoBlock2DFilesHaveTheRightCounts) {
  const Grid g = two_block_grid(2);
  const std::string dir = temp_path("vtk2d");
  write_vtk(g, fields_for(g), dir, "flow");
  const std::string vtm = read_text(dir + "/flow.vtm");
  EXPECT_NE(vtm.find("vtkMultiBlockDataSet"), std::string::npos);
  EXPECT_NE(vtm.find("file=\"flow_b0.vts\""), std::string::npos);
  EXPECT_NE(vtm.find("file=\"flow_b1.vts\""), std::string::npos);
  for (int n = 0; n < 2; ++n) {
    const Block &b = g.blocks[n];
    const std::string file = read_text(dir + "/flow_b" + std::to_string(n) + ".vts");
    ASSERT_FALSE(file.empty());
    // the XML around the binary data, for the element checks
    const std::string xml = xml_part(file) + file.substr(file.rfind("</AppendedData>"));
    EXPECT_NE(xml.find("<StructuredGrid WholeExtent=\"0 " + std::to_string(b.ni) + " 0 " + std::to_string(b.nj) +
                       " 0 0\">"),
              std::string::npos);
    // the values exactly, bit for bit (binary), in the block's cell order
    const std::size_t first = n == 0 ? 0 : g.blocks[0].cell_count();
    const auto rho = data_array(file, "density"), vel = data_array(file, "velocity");
    ASSERT_EQ(rho.size(), b.cell_count());
    ASSERT_EQ(vel.size(), 3 * b.cell_count());
    const auto f = fields_for(g);
    for (std::size_t c = 0; c < b.cell_count(); ++c) {
      EXPECT_TRUE(same_bits(rho[c], f[0].values[first + c])) << c;
      for (int d = 0; d < 3; ++d) EXPECT_TRUE(same_bits(vel[3 * c + d], f[1].values[3 * (first + c) + d])) << c;
    }
    // Points: the one DataArray without a Name; z = 0 in 2D
    const auto pts = xml.find("<Points>");
    ASSERT_NE(pts, std::string::npos);
    const auto xyz = appended_values(file, xml.find("<DataArray", pts));
    ASSERT_EQ(xyz.size(), 3 * b.node_count());
    for (std::size_t p = 0; p < b.node_count(); ++p) {
      EXPECT_TRUE(same_bits(xyz[3 * p], b.x[p]) && same_bits(xyz[3 * p + 1], b.y[p])) << p;
      EXPECT_EQ(xyz[3 * p + 2], 0.0) << p;
    }
    // Balanced elements: a crude well-formedness check.
    for (const char *tag : {"VTKFile", "StructuredGrid", "Piece", "CellData", "Points", "AppendedData"}) {
      const std::string t = tag;
      std::size_t opens = 0, closes = 0;
      for (auto p = xml.find("<" + t); p != std::string::npos; p = xml.find("<" + t, p + 1))
        if (xml[p + 1 + t.size()] == ' ' || xml[p + 1 + t.size()] == '>') ++opens;
      for (auto p = xml.find("</" + t + ">"); p != std::string::npos; p = xml.find("</" + t + ">", p + 1)) ++closes;
      EXPECT_EQ(opens, 1u) << tag;
      EXPECT_EQ(closes, 1u) << tag;
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(Vtk, ThreeDExtent) {
  const Grid g = two_block_grid(3);
  const std::string dir = temp_path("vtk3d");
  write_vtk(g, fields_for(g), dir, "f3");
  const std::string file = read_text(dir + "/f3_b1.vts");
  EXPECT_NE(xml_part(file).find("WholeExtent=\"0 2 0 4 0 2\""), std::string::npos);
  EXPECT_EQ(data_array(file, "density").size(), g.blocks[1].cell_count());
  const auto pts = xml_part(file).find("<Points>");
  ASSERT_NE(pts, std::string::npos);
  const auto xyz = appended_values(file, file.find("<DataArray", pts));
  ASSERT_EQ(xyz.size(), 3 * g.blocks[1].node_count());
  for (std::size_t p = 0; p < g.blocks[1].node_count(); ++p) EXPECT_TRUE(same_bits(xyz[3 * p + 2], g.blocks[1].z[p]));
  std::filesystem::remove_all(dir);
}

TEST(Vtk, RefusesWrongSizeAndNaNNamingTheField) {
  const Grid g = two_block_grid(2);
  const std::string dir = temp_path("vtkbad");
  auto f = fields_for(g);
  f[1].values.pop_back();
  EXPECT_NE(error_of([&] { write_vtk(g, f, dir, "x"); }).find("velocity"), std::string::npos);
  f = fields_for(g);
  f[0].values[5] = std::numeric_limits<double>::quiet_NaN();
  const std::string e = error_of([&] { write_vtk(g, f, dir, "x"); });
  EXPECT_NE(e.find("density"), std::string::npos) << e;
  EXPECT_NE(e.find("NaN"), std::string::npos) << e;
  EXPECT_TRUE(read_text(dir + "/x.vtm").empty()); // nothing written
  std::filesystem::remove_all(dir);
}

class StateFile : public ::testing::Test {
protected:
  void SetUp() override {
    grid = two_block_grid(2);
    hd.dim = 2;
    hd.cells = grid.cell_count();
    hd.nvar = 4;
    hd.mach = 0.8;
    hd.alpha_deg = 1.25;
    hd.gamma = 1.4;
    hd.muscl_order = 1;
    hd.limiter_k = 0.3;
    hd.entropy_fix = 0.07;
    hd.farfield_vortex = true;
    hd.grid_signature = grid_signature(grid);
    for (std::size_t m = 0; m < hd.cells * 4; ++m) q.push_back(std::sin(0.37 * m) / 3.0 + 1e-3 * m);
    q[0] = -0.0;
    q[1] = std::numeric_limits<double>::denorm_min();
    q[2] = std::numeric_limits<double>::max();
    q[3] = 0.1;
    path = temp_path("state.txt");
    write_state(path, hd, q);
  }
  void TearDown() override {
    std::remove(path.c_str());
    std::remove(temp_path("bad_state.txt").c_str());
  }
  // The message names the file and holds `why`.
  void expect_refused(const std::string &text, const std::string &why) {
    const std::string bad = temp_path("bad_state.txt");
    write_text(bad, text);
    const std::string e = error_of([&] { read_state(bad, nullptr); });
    EXPECT_NE(e.find(bad), std::string::npos) << why << ": " << e;
    EXPECT_NE(e.find(why), std::string::npos) << why << ": " << e;
  }
  Grid grid;
  StateHeader hd;
  std::vector<double> q;
  std::string path;
};

TEST_F(StateFile, RoundTripIsBitExact) {
  StateHeader back;
  const auto r = read_state(path, &back);
  ASSERT_EQ(r.size(), q.size());
  for (std::size_t m = 0; m < q.size(); ++m) EXPECT_TRUE(same_bits(r[m], q[m])) << m;
  EXPECT_EQ(back.dim, 2);
  EXPECT_EQ(back.cells, hd.cells);
  EXPECT_EQ(back.nvar, 4);
  EXPECT_TRUE(same_bits(back.mach, 0.8));
  EXPECT_TRUE(same_bits(back.alpha_deg, 1.25));
  EXPECT_TRUE(same_bits(back.gamma, 1.4));
  EXPECT_EQ(back.grid_signature, grid_signature(grid));
  EXPECT_TRUE(back.has_scheme);
  EXPECT_EQ(back.muscl_order, 1);
  EXPECT_TRUE(same_bits(back.limiter_k, 0.3));
  EXPECT_TRUE(same_bits(back.entropy_fix, 0.07));
  EXPECT_TRUE(back.farfield_vortex);
  EXPECT_EQ(state_mismatch(back, hd), "");
}

// A state of another flow or scheme is named by the option that differs, with
// both values; a format-1 file (no scheme keys) still reads, but is no
// state to linearize about.
TEST_F(StateFile, MismatchNamesTheFieldAndBothValues) {
  const StateHeader back = [&] { StateHeader h; read_state(path, &h); return h; }();
  const auto mismatch = [&](auto change) {
    StateHeader run = hd;
    change(run);
    return state_mismatch(back, run);
  };
  EXPECT_EQ(mismatch([](StateHeader &h) { h.gamma = 1.3; }), "-gamma is 1.4 in the state file, 1.3 in this run");
  EXPECT_EQ(mismatch([](StateHeader &h) { h.muscl_order = 2; }), "-muscl_order is 1 in the state file, 2 in this run");
  EXPECT_EQ(mismatch([](StateHeader &h) { h.limiter_k = 1.0; }),
            "-muscl_limiter_k is 0.3 in the state file, 1 in this run");
  EXPECT_EQ(mismatch([](StateHeader &h) { h.entropy_fix = 0.05; }),
            "-flux_entropy_fix is 0.07 in the state file, 0.05 in this run");
  EXPECT_EQ(mismatch([](StateHeader &h) { h.farfield_vortex = false; }),
            "-farfield_vortex is true in the state file, false in this run");
  EXPECT_EQ(mismatch([](StateHeader &h) { h.mach = 0.5; }), "-mach is 0.8 in the state file, 0.5 in this run");
  EXPECT_NE(mismatch([](StateHeader &h) { h.grid_signature += "x"; }).find("the grid is"), std::string::npos);
  EXPECT_EQ(mismatch([](StateHeader &h) { h.limiter_k = 0.3 * (1 + 1e-14); }), ""); // the same value, other digits

  std::string old = read_text(path);
  old.replace(old.find("sdeu-state 2"), 12, "sdeu-state 1");
  for (const char *key : {"muscl_order", "limiter_k", "entropy_fix", "farfield_vortex"}) {
    const auto at = old.find(std::string(key) + " = ");
    old.erase(at, old.find('\n', at) + 1 - at);
  }
  const std::string p1 = temp_path("format1_state.txt");
  write_text(p1, old);
  StateHeader h1;
  EXPECT_EQ(read_state(p1, &h1).size(), q.size());
  EXPECT_FALSE(h1.has_scheme);
  EXPECT_NE(state_mismatch(h1, hd).find("format 1"), std::string::npos);
  // the scheme keys belong to format 2 only
  write_text(p1, old.replace(old.find("gamma = "), 0, "limiter_k = 1\n"));
  EXPECT_NE(error_of([&] { read_state(p1, nullptr); }).find("unknown key 'limiter_k'"), std::string::npos);
  std::remove(p1.c_str());
}

TEST_F(StateFile, RefusesTruncatedBadHeaderAndNaN) {
  const std::string good = read_text(path);
  expect_refused(good.substr(0, good.size() / 2), "truncated");
  expect_refused(good.substr(0, good.rfind("end")), "truncated");
  const auto last_line = good.rfind('\n', good.rfind("end") - 2);
  expect_refused(good.substr(0, last_line + 5), "truncated");
  std::string s = good;
  s.replace(s.find("nvar = 4"), 8, "nvar = x");
  expect_refused(s, "nvar");
  s = good;
  s.replace(s.find("cells = "), 8, "cellz = ");
  expect_refused(s, "cellz");
  s = good;
  s.replace(s.find("sdeu-state 2"), 12, "sdeu-state 9");
  expect_refused(s, "sdeu-state 9");
  s = good;
  const auto d = s.find("data\n") + 5;
  s.replace(d, s.find(' ', d) - d, "nan");
  expect_refused(s, "NaN");
  expect_refused(good + "1 2 3 4\n", "after the 'end' line");
  s = good;
  s.replace(s.find("cells = 20"), 10, "cells = 21");
  expect_refused(s, "wrong cell count");
  s = good;
  s.replace(s.find("cells = 20"), 10, "cells = 19");
  expect_refused(s, "wrong cell count");
  s = good;
  s.erase(s.find("gamma = "), s.find('\n', s.find("gamma = ")) + 1 - s.find("gamma = "));
  expect_refused(s, "missing key 'gamma'");
  s = good;
  s.erase(s.find("limiter_k = "), s.find('\n', s.find("limiter_k = ")) + 1 - s.find("limiter_k = "));
  expect_refused(s, "missing key 'limiter_k'");
  s = good;
  s.replace(s.find("farfield_vortex = 1"), 19, "farfield_vortex = 2");
  expect_refused(s, "farfield_vortex = '2'");
  const std::string missing = temp_path("no_such_state.txt");
  EXPECT_NE(error_of([&] { read_state(missing, nullptr); }).find(missing), std::string::npos);
}

TEST_F(StateFile, WriteRefusesNaNAndWrongCount) {
  const std::string other = temp_path("state2.txt");
  auto q2 = q;
  q2[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of([&] { write_state(other, hd, q2); }).find(other), std::string::npos);
  q2 = q;
  q2.pop_back();
  EXPECT_NE(error_of([&] { write_state(other, hd, q2); }).find(other), std::string::npos);
  // The good file survives a refused overwrite.
  q2[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(write_state(path, hd, q2), std::runtime_error);
  EXPECT_EQ(read_state(path, nullptr).size(), q.size());
  std::remove(other.c_str());
}

TEST(GridSignature, ChangesWithOneCoordinate) {
  const Grid a = two_block_grid(2);
  Grid b = a;
  EXPECT_EQ(grid_signature(a), grid_signature(b));
  b.blocks[1].y[3] = std::nextafter(b.blocks[1].y[3], 2.0);
  EXPECT_NE(grid_signature(a), grid_signature(b));
  EXPECT_NE(grid_signature(a), grid_signature(two_block_grid(2, 3, 3)));
  Grid c = two_block_grid(3), e = c;
  e.blocks[0].z[10] += 1e-9;
  EXPECT_NE(grid_signature(c), grid_signature(e));
  EXPECT_EQ(grid_signature(a).find('\n'), std::string::npos);
}

TEST(Csv, RoundTrip) {
  const std::string path = temp_path("table.csv");
  const std::vector<std::string> cols = {"iter", "residual", "cl"};
  const std::vector<std::vector<double>> rows = {
      {0, 1.0, -0.0}, {1, 3.5e-7, 0.123456789012}, {2, 1.0 / 3.0, -12.5}, {3, 1e300, 2.0 / 3.0}};
  write_csv(path, cols, rows, "convergence history\nmach = 0.8");
  const std::string text = read_text(path);
  EXPECT_EQ(text.rfind("# convergence history\n# mach = 0.8\niter,residual,cl\n", 0), 0u) << text;
  std::vector<std::string> back_cols;
  const auto back = read_csv(path, &back_cols);
  EXPECT_EQ(back_cols, cols);
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < cols.size(); ++c)
      EXPECT_NEAR(back[r][c], rows[r][c], 1e-11 * std::fabs(rows[r][c])) << r << "," << c;
  EXPECT_THROW(write_csv(path, cols, {{1.0, 2.0}}), std::runtime_error);
  write_text(path, "a,b\n1,2\n3,x\n");
  EXPECT_NE(error_of([&] { read_csv(path, nullptr); }).find("line 3"), std::string::npos);
  std::remove(path.c_str());
}
