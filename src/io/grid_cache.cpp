// Grid cache of a case's output directory; the format is in grid_cache.hpp.
#include "io/grid_cache.hpp"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>

#include "io/fnv1a.hpp"
#include "io/json.hpp"

namespace sdeu {

namespace {

const char *const kMagic = "sdeu-grid-cache 1";
const char *const kEnd = "end-of-grid";

bool regular_file(const std::string &path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// " name=fnv1a64:<hash of the bytes>", or " name=missing"
std::string file_hash(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return " " + path + "=missing";
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Fnv1a h;
  h.bytes(bytes);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)h.h);
  return " " + path + "=fnv1a64:" + hex;
}

// A wing planform names its section files, which live beside it: all regular
// files of its directory join the signature (they are few and small).
std::string directory_hashes(const std::string &file) {
  const auto slash = file.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : file.substr(0, slash);
  std::vector<std::string> names;
  if (DIR *d = ::opendir(dir.c_str())) {
    while (const dirent *e = ::readdir(d))
      if (regular_file(dir + "/" + e->d_name)) names.push_back(dir + "/" + e->d_name);
    ::closedir(d);
  }
  std::sort(names.begin(), names.end());
  std::string out;
  for (const auto &n : names) out += file_hash(n);
  return out;
}

void put(std::ostringstream &o, const char *key, double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, " %s=%.17g", key, v);
  o << buf;
}

template <class T> void put_raw(std::string &out, const T &v) {
  out.append(reinterpret_cast<const char *>(&v), sizeof v);
}

template <class T> bool get_raw(std::istream &in, T *v) {
  return bool(in.read(reinterpret_cast<char *>(v), sizeof *v));
}

bool get_doubles(std::istream &in, std::size_t n, std::vector<double> *v) {
  v->resize(n);
  return bool(in.read(reinterpret_cast<char *>(v->data()), std::streamsize(n * sizeof(double))));
}

} // namespace

std::string grid_cache_signature(const GridSpec &s, const std::vector<std::string> &programs) {
  // every field of GridSpec below: a field added to it must be added here
  std::ostringstream o;
  o << "airfoil=" << s.airfoil << " file=" << s.file << " wing=" << s.wing << " nk=" << s.nk
    << " nk_wing=" << s.nk_wing << " ni=" << s.ni << " nj=" << s.nj << " ni_wake=" << s.ni_wake
    << " ni_airfoil=" << s.ni_airfoil << " blunt_te=" << s.blunt_te << " smoothing=" << s.smoothing_iterations
    << " extrude_layers=" << s.extrude_layers << " data_dir=" << s.data_dir;
  const std::pair<const char *, double> reals[] = {
      {"span_farfield", s.span_farfield}, {"root_spacing", s.root_spacing}, {"tip_spacing", s.tip_spacing},
      {"farfield", s.farfield},           {"wall_spacing", s.wall_spacing}, {"le_spacing", s.le_spacing},
      {"te_spacing", s.te_spacing},       {"band_x0", s.band_x0},           {"band_x1", s.band_x1},
      {"band_spacing", s.band_spacing},   {"extrude", s.extrude},           {"pitch_deg", s.pitch_deg},
      {"pitch_axis", s.pitch_axis}};
  for (const auto &r : reals) put(o, r.first, r.second);
  o << " inputs:";
  const std::string airfoil = resolve_data_path(s.airfoil, s.data_dir);
  if (regular_file(airfoil)) o << file_hash(airfoil);
  if (!s.wing.empty()) o << directory_hashes(resolve_data_path(s.wing, s.data_dir));
  if (!s.file.empty()) o << file_hash(s.file);
  o << " programs:";
  for (const auto &p : programs) {
    struct stat st;
    if (::stat(p.c_str(), &st) != 0) {
      o << " " << p << "=missing";
      continue;
    }
    o << " " << p << "=" << (long long)st.st_size << "@" << (long long)st.st_mtim.tv_sec << "."
      << (long long)st.st_mtim.tv_nsec;
  }
  std::string sig = o.str();
  std::replace(sig.begin(), sig.end(), '\n', ' '); // one line
  return sig;
}

void write_grid_cache(const std::string &path, const std::string &signature, const Grid &grid) {
  std::string out = std::string(kMagic) + "\n" + signature + "\n";
  put_raw(out, std::int32_t(grid.dim));
  put_raw(out, std::uint64_t(grid.blocks.size()));
  for (const Block &b : grid.blocks) {
    put_raw(out, std::uint64_t(b.name.size()));
    out += b.name;
    put_raw(out, std::int32_t(b.ni));
    put_raw(out, std::int32_t(b.nj));
    put_raw(out, std::int32_t(b.nk));
    for (const auto *v : {&b.x, &b.y, &b.z}) out.append(reinterpret_cast<const char *>(v->data()), v->size() * sizeof(double));
  }
  put_raw(out, std::uint64_t(grid.patches.size()));
  for (const BoundaryPatch &p : grid.patches) {
    const std::int32_t f[7] = {p.block, int(p.side), p.lo[0], p.lo[1], p.hi[0], p.hi[1], int(p.kind)};
    put_raw(out, f);
  }
  out += kEnd;
  write_file_atomically(path, out);
}

bool read_grid_cache(const std::string &path, const std::string &signature, Grid *grid) {
  std::ifstream in(path, std::ios::binary);
  std::string magic, sig;
  if (!in || !std::getline(in, magic) || magic != kMagic || !std::getline(in, sig) || sig != signature) return false;
  Grid g;
  std::int32_t dim;
  std::uint64_t nblocks, npatches;
  if (!get_raw(in, &dim) || (dim != 2 && dim != 3) || !get_raw(in, &nblocks) || nblocks > 100000) return false;
  g.dim = dim;
  g.blocks.resize(nblocks);
  for (Block &b : g.blocks) {
    std::uint64_t len;
    std::int32_t n[3];
    if (!get_raw(in, &len) || len > 4096) return false;
    b.name.resize(len);
    if (!in.read(&b.name[0], std::streamsize(len)) || !get_raw(in, &n)) return false;
    if (n[0] < 1 || n[1] < 1 || n[2] < 0) return false;
    b.ni = n[0];
    b.nj = n[1];
    b.nk = n[2];
    for (auto *v : {&b.x, &b.y, &b.z})
      if (!get_doubles(in, b.node_count(), v)) return false;
  }
  if (!get_raw(in, &npatches) || npatches > 10000000) return false;
  g.patches.resize(npatches);
  for (BoundaryPatch &p : g.patches) {
    std::int32_t f[7];
    if (!get_raw(in, &f)) return false;
    if (f[0] < 0 || std::uint64_t(f[0]) >= nblocks || f[1] < 0 || f[1] > 5 || f[6] < 0 || f[6] > 2) return false;
    p.block = f[0];
    p.side = BlockSide(f[1]);
    p.lo = {f[2], f[3]};
    p.hi = {f[4], f[5]};
    p.kind = BoundaryKind(f[6]);
  }
  std::string end;
  if (!std::getline(in, end) || end != kEnd || in.peek() != std::char_traits<char>::eof()) return false;
  *grid = std::move(g);
  return true;
}

} // namespace sdeu
