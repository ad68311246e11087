// The grid cache (io/grid_cache.hpp): a cached grid comes back bit for bit
// with its patches; any change of the generator's input (an option, an input
// file, the programs) changes the signature, and a file of another signature,
// a truncated or a foreign file is a miss, never a wrong grid.
#include "io/grid_cache.hpp"
#include "io/state_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

using namespace sdeu;

namespace {

std::string temp_path(const std::string &name) {
  return ::testing::TempDir() + "sdeu_grid_cache_" + std::to_string(::getpid()) + "_" + name;
}

std::string read_all(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_all(const std::string &path, const std::string &bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

GridSpec small_c_grid() {
  GridSpec s;
  s.airfoil = "naca0012";
  s.ni = 60;
  s.nj = 8;
  s.ni_wake = 8;
  s.le_spacing = 0.01;
  s.te_spacing = 0.02;
  s.smoothing_iterations = 20;
  return s;
}

bool same_patches(const Grid &a, const Grid &b) {
  if (a.patches.size() != b.patches.size()) return false;
  for (std::size_t n = 0; n < a.patches.size(); ++n) {
    const auto &p = a.patches[n], &q = b.patches[n];
    if (p.block != q.block || p.side != q.side || p.lo != q.lo || p.hi != q.hi || p.kind != q.kind) return false;
  }
  return true;
}

} // namespace

TEST(GridCache, RoundTripBitForBit) {
  const GridSpec spec = small_c_grid();
  const Grid g = make_grid(spec);
  const std::string path = temp_path("c.cache"), sig = grid_cache_signature(spec, {});
  write_grid_cache(path, sig, g);
  Grid r;
  ASSERT_TRUE(read_grid_cache(path, sig, &r));
  EXPECT_EQ(r.dim, g.dim);
  ASSERT_EQ(r.blocks.size(), g.blocks.size());
  for (std::size_t b = 0; b < g.blocks.size(); ++b) EXPECT_EQ(r.blocks[b].name, g.blocks[b].name);
  // grid_signature hashes every coordinate's bits
  EXPECT_EQ(grid_signature(r), grid_signature(g));
  EXPECT_TRUE(same_patches(r, g));
  EXPECT_FALSE(g.patches.empty());
  ::unlink(path.c_str());
}

TEST(GridCache, ThreeDimensionalRoundTrip) {
  GridSpec spec = small_c_grid();
  spec.extrude = 0.5;
  spec.extrude_layers = 2;
  const Grid g = make_grid(spec);
  ASSERT_EQ(g.dim, 3);
  const std::string path = temp_path("e.cache"), sig = grid_cache_signature(spec, {});
  write_grid_cache(path, sig, g);
  Grid r;
  ASSERT_TRUE(read_grid_cache(path, sig, &r));
  EXPECT_EQ(grid_signature(r), grid_signature(g));
  EXPECT_TRUE(same_patches(r, g));
  ::unlink(path.c_str());
}

TEST(GridCache, SignatureNamesEveryInput) {
  const GridSpec base = small_c_grid();
  const std::string s0 = grid_cache_signature(base, {});
  EXPECT_EQ(grid_cache_signature(base, {}), s0); // deterministic
  GridSpec a = base;
  a.wall_spacing = 0.0041;
  EXPECT_NE(grid_cache_signature(a, {}), s0);
  GridSpec b = base;
  b.smoothing_iterations = 21;
  EXPECT_NE(grid_cache_signature(b, {}), s0);
  GridSpec c = base;
  c.pitch_deg = 1e-15; // 17 digits: a change in the last bits counts
  EXPECT_NE(grid_cache_signature(c, {}), s0);
  EXPECT_EQ(s0.find('\n'), std::string::npos);

  // an airfoil file: its contents join the signature
  const std::string foil = temp_path("foil.dat");
  write_all(foil, "test\n1 0\n0 0\n1 0.001\n");
  GridSpec f = base;
  f.airfoil = foil;
  const std::string sf = grid_cache_signature(f, {});
  write_all(foil, "test\n1 0\n0 0\n1 0.002\n");
  EXPECT_NE(grid_cache_signature(f, {}), sf);

  // the programs: size and time stamp
  const std::string prog = temp_path("prog");
  write_all(prog, "x");
  const std::string sp = grid_cache_signature(base, {prog});
  write_all(prog, "xy");
  EXPECT_NE(grid_cache_signature(base, {prog}), sp);
  ::unlink(foil.c_str());
  ::unlink(prog.c_str());
}

TEST(GridCache, MissesNeverReadAWrongGrid) {
  const GridSpec spec = small_c_grid();
  const Grid g = make_grid(spec);
  const std::string path = temp_path("m.cache"), sig = grid_cache_signature(spec, {});
  Grid r;
  EXPECT_FALSE(read_grid_cache(path, sig, &r)); // no file
  write_grid_cache(path, sig, g);
  EXPECT_FALSE(read_grid_cache(path, sig + " other", &r)); // another signature
  const std::string bytes = read_all(path);
  for (std::size_t cut : {bytes.size() - 1, bytes.size() / 2, sig.size() + 30}) {
    write_all(path, bytes.substr(0, cut));
    EXPECT_FALSE(read_grid_cache(path, sig, &r)) << "cut at " << cut;
  }
  write_all(path, bytes + "x"); // trailing bytes
  EXPECT_FALSE(read_grid_cache(path, sig, &r));
  write_all(path, "sdeu-state 2\n" + sig + "\n");
  EXPECT_FALSE(read_grid_cache(path, sig, &r));
  EXPECT_TRUE(r.blocks.empty()); // untouched by every miss
  ::unlink(path.c_str());
}
