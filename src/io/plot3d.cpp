// Formatted Plot3D grid files (multi-block and single-block, 2D and 3D); see
// plot3d.hpp. Numbers are converted with std::to_chars / std::from_chars:
// independent of the C locale, and 17 significant digits give a bit-exact
// round trip of IEEE doubles. The layout of a file read is found by trying the
// four Plot3D layouts against its header and its number of values.
#include "io/plot3d.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>
#include <vector>

namespace sdeu {

namespace {

// ---------------------------------------------------------------- writing --

class TmpFile {
public:
  TmpFile(const std::string &final_path) : tmp_(final_path + ".tmp"), path_(final_path) {
    f_ = std::fopen(tmp_.c_str(), "wb");
    if (!f_) fail("cannot create", tmp_);
  }
  ~TmpFile() {
    if (f_) std::fclose(f_);
    if (!done_) std::remove(tmp_.c_str());
  }
  void write(const std::string &s) {
    if (std::fwrite(s.data(), 1, s.size(), f_) != s.size()) fail("cannot write", tmp_);
  }
  void commit() {
    if (std::fflush(f_) != 0 || ::fsync(fileno(f_)) != 0) fail("cannot write", tmp_);
    const int rc = std::fclose(f_);
    f_ = nullptr;
    if (rc != 0) fail("cannot close", tmp_);
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) fail("cannot rename", tmp_, (" to '" + path_ + "'").c_str());
    done_ = true;
  }

private:
  // names the grid file the user asked for (the temporary file beside it is ours)
  [[noreturn]] void fail(const char *what, const std::string &, const char * = "") {
    const int e = errno;
    throw std::runtime_error("cannot write grid file '" + path_ + "' (" + what + " " + tmp_ + "): " + std::strerror(e));
  }
  std::FILE *f_ = nullptr;
  std::string tmp_, path_;
  bool done_ = false;
};

void append_number(std::string &out, double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  out.append(buf, r.ptr);
}

// ---------------------------------------------------------------- reading --

struct Tokens {
  std::string text;
  std::vector<double> value;
  std::vector<std::size_t> offset; // of each token in text
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

std::size_t line_of(const Tokens &t, std::size_t tok) {
  const std::size_t end = tok < t.offset.size() ? t.offset[tok] : t.text.size();
  std::size_t line = 1;
  for (std::size_t p = 0; p < end; ++p) line += t.text[p] == '\n';
  return line;
}

std::string token_text(const Tokens &t, std::size_t tok) {
  std::size_t b = t.offset[tok], e = b;
  while (e < t.text.size() && !is_space(t.text[e]) && e - b < 40) ++e;
  return t.text.substr(b, e - b);
}

// "token #n ('text', line l)", n counted from 1.
std::string where(const Tokens &t, std::size_t tok) {
  std::ostringstream os;
  os << "token #" << tok + 1 << " ('" << token_text(t, tok) << "', line " << line_of(t, tok) << ")";
  return os.str();
}

Tokens tokenize(const std::string &path) {
  Tokens t;
  {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw std::runtime_error("cannot open grid file '" + path + "': " + std::strerror(errno));
    std::ostringstream ss;
    ss << f.rdbuf();
    if (f.bad()) throw std::runtime_error("cannot read grid file '" + path + "'");
    t.text = ss.str();
  }
  const std::string &s = t.text;
  std::string tok;
  for (std::size_t p = 0; p < s.size();) {
    if (is_space(s[p])) { ++p; continue; }
    const std::size_t b = p;
    while (p < s.size() && !is_space(s[p])) ++p;
    tok.assign(s, b, p - b);
    for (char &c : tok)
      if (c == 'd' || c == 'D') c = 'e'; // Fortran double-precision exponent
    const char *first = tok.data(), *last = tok.data() + tok.size();
    if (first + 1 < last && *first == '+' && *(first + 1) != '-') ++first;
    double v = 0.0;
    const auto r = std::from_chars(first, last, v);
    t.offset.push_back(b);
    if (r.ec != std::errc() || r.ptr != last) {
      std::ostringstream os;
      os << "grid file '" << path << "': " << where(t, t.offset.size() - 1) << (r.ec == std::errc::result_out_of_range ? " is out of range" : " is not a number");
      throw std::runtime_error(os.str());
    }
    t.value.push_back(v);
  }
  return t;
}

struct Layout {
  bool multi = true;
  int dim = 2;
  std::vector<std::array<long long, 3>> nodes; // per block; [2] = 1 in 2D
  std::size_t header = 0;                      // tokens before the coordinates
  std::size_t expected = 0;                    // total tokens this layout needs
  std::string problem;                         // empty if the header is valid
  std::string name() const {
    return std::string(multi ? "multi-block " : "single-block ") + (dim == 2 ? "2D" : "3D");
  }
};

bool positive_int(double v) { return v >= 1.0 && v <= 2147483647.0 && v == std::floor(v); }

Layout try_layout(const Tokens &t, bool multi, int dim) {
  Layout L;
  L.multi = multi;
  L.dim = dim;
  const std::size_t n = t.value.size();
  std::size_t pos = 0, nb = 1;
  if (multi) {
    if (n == 0) { L.problem = "no block count"; return L; }
    if (!positive_int(t.value[0])) { L.problem = "block count " + where(t, 0) + " is not a positive integer"; return L; }
    nb = std::size_t(t.value[0]);
    pos = 1;
  }
  if (pos + nb * dim > n) {
    L.problem = "header of " + std::to_string(nb) + " block(s) needs " + std::to_string(pos + nb * dim) +
                " numbers, the file has " + std::to_string(n);
    return L;
  }
  const double cap = 9.0e15;
  double total = double(pos + nb * dim);
  for (std::size_t b = 0; b < nb; ++b) {
    std::array<long long, 3> d{1, 1, 1};
    for (int c = 0; c < dim; ++c, ++pos) {
      if (!positive_int(t.value[pos])) {
        L.problem = "node count " + where(t, pos) + " of block " + std::to_string(b) + " is not a positive integer";
        return L;
      }
      d[c] = (long long)t.value[pos];
    }
    total += double(dim) * double(d[0]) * double(d[1]) * double(d[2]);
    L.nodes.push_back(d);
  }
  L.header = pos;
  L.expected = total > cap ? std::size_t(cap) : std::size_t(total);
  return L;
}

std::string describe(const Layout &L) {
  std::ostringstream os;
  os << L.name();
  if (!L.problem.empty()) return os.str() + ": " + L.problem;
  os << " (" << L.nodes.size() << " block" << (L.nodes.size() == 1 ? "" : "s") << ": ";
  for (std::size_t b = 0; b < L.nodes.size() && b < 4; ++b) {
    os << (b ? ", " : "") << L.nodes[b][0] << "x" << L.nodes[b][1];
    if (L.dim == 3) os << "x" << L.nodes[b][2];
  }
  if (L.nodes.size() > 4) os << ", ...";
  os << " nodes) needs " << L.expected << " numbers";
  return os.str();
}

} // namespace

void write_plot3d(const Grid &g, const std::string &path) {
  if (g.dim != 2 && g.dim != 3)
    throw std::runtime_error("grid file '" + path + "': grid dim " + std::to_string(g.dim) + " is not 2 or 3");
  for (std::size_t b = 0; b < g.blocks.size(); ++b) {
    const Block &bl = g.blocks[b];
    const std::size_t n = bl.node_count();
    if (bl.x.size() != n || bl.y.size() != n || (g.dim == 3 && bl.z.size() != n) || bl.ni < 1 || bl.nj < 1 ||
        (g.dim == 3 && bl.nk < 1))
      throw std::runtime_error("grid file '" + path + "': block " + std::to_string(b) + " '" + bl.name +
                               "' has bad cell counts or coordinate arrays of the wrong size");
    for (std::size_t p = 0; p < n; ++p)
      if (!std::isfinite(bl.x[p]) || !std::isfinite(bl.y[p]) || (g.dim == 3 && !std::isfinite(bl.z[p])))
        throw std::runtime_error("grid file '" + path + "': block " + std::to_string(b) + " '" + bl.name +
                                 "' node " + std::to_string(p) + " has a non-finite coordinate");
  }
  TmpFile f(path);
  std::string out = std::to_string(g.blocks.size()) + "\n";
  for (const Block &bl : g.blocks) {
    out += std::to_string(bl.ni + 1) + " " + std::to_string(bl.nj + 1);
    if (g.dim == 3) out += " " + std::to_string(bl.nk + 1);
    out += "\n";
  }
  for (const Block &bl : g.blocks)
    for (int c = 0; c < g.dim; ++c) {
      const std::vector<double> &v = c == 0 ? bl.x : c == 1 ? bl.y : bl.z;
      for (std::size_t p = 0; p < v.size(); ++p) {
        append_number(out, v[p]);
        out += (p % 4 == 3 || p + 1 == v.size()) ? '\n' : ' ';
        if (out.size() > (1u << 20)) { f.write(out); out.clear(); }
      }
    }
  f.write(out);
  f.commit();
}

Grid read_plot3d(const std::string &path, int dim_hint) {
  if (dim_hint != 0 && dim_hint != 2 && dim_hint != 3)
    throw std::runtime_error("grid file '" + path + "': dim_hint " + std::to_string(dim_hint) +
                             " must be 0 (detect), 2 or 3");
  const Tokens t = tokenize(path);
  const std::size_t n = t.value.size();
  if (n == 0) throw std::runtime_error("grid file '" + path + "': the file holds no numbers");

  std::vector<Layout> all;
  for (bool multi : {true, false})
    for (int dim : {2, 3})
      if (dim_hint == 0 || dim == dim_hint) all.push_back(try_layout(t, multi, dim));
  const Layout *pick = nullptr;
  for (const Layout &L : all) {
    if (!L.problem.empty() || L.expected != n) continue;
    bool ok = true;
    for (const auto &d : L.nodes) ok = ok && d[0] >= 2 && d[1] >= 2 && (L.dim == 2 || d[2] >= 2);
    if (ok) { pick = &L; break; }
    if (!pick) pick = &L; // fits, but has a node count < 2: reported below
  }
  if (!pick) {
    std::ostringstream os;
    os << "grid file '" << path << "': " << n << " numbers do not fit a formatted Plot3D grid";
    if (dim_hint) os << " of dimension " << dim_hint;
    for (const Layout &L : all) {
      os << "; " << describe(L);
      if (L.problem.empty())
        os << " (" << (L.expected > n ? L.expected - n : n - L.expected)
           << (L.expected > n ? " too few: file truncated?)" : " too many)");
    }
    throw std::runtime_error(os.str());
  }
  const Layout &L = *pick;
  const char *dname[3] = {"i", "j", "k"};
  for (std::size_t b = 0; b < L.nodes.size(); ++b)
    for (int c = 0; c < L.dim; ++c)
      if (L.nodes[b][c] < 2) {
        const std::size_t tok = (L.multi ? 1 : 0) + b * L.dim + c;
        throw std::runtime_error("grid file '" + path + "': " + L.name() + " block " + std::to_string(b) + " has " +
                                 std::to_string(L.nodes[b][c]) + " node in " + dname[c] + " (" + where(t, tok) +
                                 "); a block needs >= 2 nodes in every direction");
      }

  Grid g;
  g.dim = L.dim;
  std::size_t pos = L.header;
  for (std::size_t b = 0; b < L.nodes.size(); ++b) {
    Block bl;
    bl.name = "block" + std::to_string(b);
    bl.resize(int(L.nodes[b][0] - 1), int(L.nodes[b][1] - 1), L.dim == 3 ? int(L.nodes[b][2] - 1) : 0);
    const std::size_t nn = bl.node_count();
    for (int c = 0; c < L.dim; ++c) {
      std::vector<double> &v = c == 0 ? bl.x : c == 1 ? bl.y : bl.z;
      for (std::size_t p = 0; p < nn; ++p, ++pos) {
        v[p] = t.value[pos];
        if (!std::isfinite(v[p])) {
          std::ostringstream os;
          os << "grid file '" << path << "': non-finite " << "xyz"[c]
             << " coordinate " << where(t, pos) << " at block " << b << " node (" << p % bl.nodes_i() << ","
             << p / bl.nodes_i() % bl.nodes_j();
          if (L.dim == 3) os << "," << p / (std::size_t(bl.nodes_i()) * bl.nodes_j());
          os << ")";
          throw std::runtime_error(os.str());
        }
      }
    }
    g.blocks.push_back(std::move(bl));
  }
  return g;
}

} // namespace sdeu
