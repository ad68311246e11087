// State file writer/reader and grid signature; the format is documented in
// state_file.hpp. Numbers: std::to_chars(17 digits) / std::from_chars, exact
// and independent of the C locale.
#include "io/state_file.hpp"

#include "io/fnv1a.hpp"
#include "io/json.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <cstdio>
#include <stdexcept>

namespace sdeu {

namespace {

const char *const kFormat = "sdeu-state 2";
const char *const kFormat1 = "sdeu-state 1"; // before the scheme keys: still read

void append_number(std::string &out, double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  out.append(buf, r.ptr);
}

std::string trim(const std::string &s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

[[noreturn]] void fail(const std::string &path, const std::string &what) {
  throw std::runtime_error("state file '" + path + "': " + what);
}

// Parses a whole token as a double (no trailing characters); false if not.
bool parse_double(const char *first, const char *last, double &v) {
  const auto r = std::from_chars(first, last, v);
  return r.ec == std::errc() && r.ptr == last;
}

} // namespace

std::string grid_signature(const Grid &grid) {
  Fnv1a h;
  h.u64(std::uint64_t(grid.dim));
  h.u64(grid.blocks.size());
  std::string sig = std::to_string(grid.dim) + "d ";
  for (std::size_t n = 0; n < grid.blocks.size(); ++n) {
    const Block &b = grid.blocks[n];
    if (n) sig += '+';
    sig += std::to_string(b.ni) + "x" + std::to_string(b.nj) + "x" + std::to_string(b.nk);
    h.u64(std::uint64_t(b.ni)); h.u64(std::uint64_t(b.nj)); h.u64(std::uint64_t(b.nk));
    for (double v : b.x) h.real(v);
    for (double v : b.y) h.real(v);
    if (grid.dim == 3)
      for (double v : b.z) h.real(v);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)h.h);
  return sig + " fnv1a64=" + hex;
}

void write_state(const std::string &path, const StateHeader &hd, const std::vector<double> &q) {
  const auto bad = [&](const std::string &what) { fail(path, "cannot write: " + what); };
  if (hd.dim != 2 && hd.dim != 3) bad("dim " + std::to_string(hd.dim) + " is not 2 or 3");
  if (hd.nvar < 1) bad("nvar " + std::to_string(hd.nvar) + " < 1");
  if (hd.cells == 0) bad("zero cells");
  if (q.size() != hd.cells * std::size_t(hd.nvar))
    bad(std::to_string(q.size()) + " values for " + std::to_string(hd.cells) + " cells x " +
        std::to_string(hd.nvar) + " variables");
  if (!std::isfinite(hd.mach) || !std::isfinite(hd.alpha_deg) || !std::isfinite(hd.gamma) ||
      !std::isfinite(hd.limiter_k) || !std::isfinite(hd.entropy_fix))
    bad("non-finite mach, alpha_deg, gamma, limiter_k or entropy_fix");
  if (!hd.has_scheme) bad("header without the scheme (muscl_order, limiter_k, entropy_fix, farfield_vortex)");
  if (hd.grid_signature.find_first_of("\r\n") != std::string::npos) bad("grid signature holds a line break");
  for (std::size_t m = 0; m < q.size(); ++m)
    if (!std::isfinite(q[m]))
      bad(std::string(std::isnan(q[m]) ? "NaN" : "infinite") + " value at cell " + std::to_string(m / hd.nvar) +
          ", variable " + std::to_string(m % hd.nvar));
  std::string out = "# sdeu steady state (format documented in src/io/state_file.hpp)\n";
  out += std::string("format = ") + kFormat + "\n";
  out += "dim = " + std::to_string(hd.dim) + "\n";
  out += "cells = " + std::to_string(hd.cells) + "\n";
  out += "nvar = " + std::to_string(hd.nvar) + "\n";
  out += "mach = "; append_number(out, hd.mach); out += '\n';
  out += "alpha_deg = "; append_number(out, hd.alpha_deg); out += '\n';
  out += "gamma = "; append_number(out, hd.gamma); out += '\n';
  out += "muscl_order = " + std::to_string(hd.muscl_order) + "\n";
  out += "limiter_k = "; append_number(out, hd.limiter_k); out += '\n';
  out += "entropy_fix = "; append_number(out, hd.entropy_fix); out += '\n';
  out += std::string("farfield_vortex = ") + (hd.farfield_vortex ? "1" : "0") + "\n";
  out += "grid_signature = " + hd.grid_signature + "\n";
  out += "data\n";
  out.reserve(out.size() + q.size() * 25 + 8);
  for (std::size_t c = 0; c < hd.cells; ++c) {
    for (int v = 0; v < hd.nvar; ++v) {
      if (v) out += ' ';
      append_number(out, q[c * hd.nvar + v]);
    }
    out += '\n';
  }
  out += "end\n";
  write_file_atomically(path, out);
}

std::vector<double> read_state(const std::string &path, StateHeader *header) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open (missing or unreadable)");
  std::string line;
  std::size_t lineno = 0;
  std::map<std::string, std::string> kv;
  bool data = false;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    if (t == "data") { data = true; break; }
    const auto eq = t.find('=');
    if (eq == std::string::npos) fail(path, "bad header line " + std::to_string(lineno) + ": '" + t + "'");
    const std::string key = trim(t.substr(0, eq)), value = trim(t.substr(eq + 1));
    if (!kv.emplace(key, value).second) fail(path, "bad header: key '" + key + "' repeated");
  }
  if (!data) fail(path, "bad header: no 'data' line (truncated or not a state file)");

  static const char *const keys[] = {"format", "dim", "cells", "nvar", "mach", "alpha_deg", "gamma", "grid_signature"};
  static const char *const scheme_keys[] = {"muscl_order", "limiter_k", "entropy_fix", "farfield_vortex"};
  if (!kv.count("format")) fail(path, "bad header: missing key 'format'");
  const bool format1 = kv["format"] == kFormat1;
  if (!format1 && kv["format"] != kFormat)
    fail(path, "bad header: format '" + kv["format"] + "', expected '" + kFormat + "' (or the older '" + kFormat1 + "')");
  for (const auto &p : kv) {
    bool known = false;
    for (const char *k : keys) known = known || p.first == k;
    for (const char *k : scheme_keys) known = known || (!format1 && p.first == k);
    if (!known) fail(path, "bad header: unknown key '" + p.first + "'");
  }
  for (const char *k : keys)
    if (!kv.count(k)) fail(path, std::string("bad header: missing key '") + k + "'");
  if (!format1)
    for (const char *k : scheme_keys)
      if (!kv.count(k)) fail(path, std::string("bad header: missing key '") + k + "'");
  const auto integer = [&](const char *k, long long lo) {
    const std::string &s = kv[k];
    long long v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size() || v < lo)
      fail(path, std::string("bad header: ") + k + " = '" + s + "'");
    return v;
  };
  const auto real = [&](const char *k) {
    const std::string &s = kv[k];
    double v = 0;
    if (!parse_double(s.data(), s.data() + s.size(), v) || !std::isfinite(v))
      fail(path, std::string("bad header: ") + k + " = '" + s + "'");
    return v;
  };
  StateHeader hd;
  hd.dim = int(integer("dim", 2));
  if (hd.dim != 2 && hd.dim != 3) fail(path, "bad header: dim = " + std::to_string(hd.dim));
  hd.cells = std::size_t(integer("cells", 1));
  const long long nvar = integer("nvar", 1);
  if (nvar > 1000) fail(path, "bad header: nvar = " + std::to_string(nvar));
  hd.nvar = int(nvar);
  hd.mach = real("mach");
  hd.alpha_deg = real("alpha_deg");
  hd.gamma = real("gamma");
  hd.has_scheme = !format1;
  if (!format1) {
    hd.muscl_order = int(integer("muscl_order", 1));
    hd.limiter_k = real("limiter_k");
    hd.entropy_fix = real("entropy_fix");
    const std::string &v = kv["farfield_vortex"];
    if (v != "0" && v != "1") fail(path, "bad header: farfield_vortex = '" + v + "', expected 0 or 1");
    hd.farfield_vortex = v == "1";
  }
  hd.grid_signature = kv["grid_signature"];

  std::vector<double> q;
  q.reserve(hd.cells * hd.nvar);
  for (std::size_t c = 0; c < hd.cells; ++c) {
    if (!std::getline(in, line))
      fail(path, "truncated data: " + std::to_string(c) + " of " + std::to_string(hd.cells) + " cells");
    ++lineno;
    const char *p = line.data(), *end = p + line.size();
    if (end > p && end[-1] == '\r') --end;
    if (trim(line) == "end")
      fail(path, "'end' after " + std::to_string(c) + " of " + std::to_string(hd.cells) + " cells (wrong cell count)");
    int count = 0;
    while (p < end) {
      while (p < end && (*p == ' ' || *p == '\t')) ++p;
      if (p == end) break;
      const char *tok = p;
      while (p < end && *p != ' ' && *p != '\t') ++p;
      double v = 0;
      if (!parse_double(tok, p, v))
        fail(path, "line " + std::to_string(lineno) + ": bad number '" + std::string(tok, p) + "'");
      if (!std::isfinite(v))
        fail(path, "line " + std::to_string(lineno) + ": " + (std::isnan(v) ? "NaN" : "infinite") + " value");
      if (++count <= hd.nvar) q.push_back(v);
    }
    if (count != hd.nvar)
      fail(path, "line " + std::to_string(lineno) + ": " + std::to_string(count) + " values, expected nvar = " +
                     std::to_string(hd.nvar) + (in.eof() ? " (truncated)" : ""));
  }
  if (!std::getline(in, line) || trim(line) != "end")
    fail(path, "no 'end' line after " + std::to_string(hd.cells) + " cells (truncated or wrong cell count)");
  while (std::getline(in, line))
    if (!trim(line).empty()) fail(path, "data after the 'end' line (wrong cell count?)");
  if (header) *header = hd;
  return q;
}

namespace {

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  // the shortest text that reads back the same (17 digits print 0.05 as 0.050000000000000003)
  for (int digits = 1; digits <= 17; ++digits) {
    char s[40];
    std::snprintf(s, sizeof s, "%.*g", digits, v);
    if (std::strtod(s, nullptr) == v) return s;
  }
  return buf;
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max({1.0, std::abs(a), std::abs(b)}); }

} // namespace

std::string state_mismatch(const StateHeader &found, const StateHeader &expected) {
  const auto differs = [](const std::string &what, const std::string &in_state, const std::string &here) {
    return what + " is " + in_state + " in the state file, " + here + " in this run";
  };
  if (found.dim != expected.dim) return differs("the dimension", std::to_string(found.dim) + "D", std::to_string(expected.dim) + "D");
  if (found.grid_signature != expected.grid_signature)
    return differs("the grid", "'" + found.grid_signature + "'", "'" + expected.grid_signature + "'");
  if (!same(found.mach, expected.mach)) return differs("-mach", number(found.mach), number(expected.mach));
  if (!same(found.alpha_deg, expected.alpha_deg)) return differs("-alpha", number(found.alpha_deg), number(expected.alpha_deg));
  if (!same(found.gamma, expected.gamma)) return differs("-gamma", number(found.gamma), number(expected.gamma));
  if (!found.has_scheme)
    return "the state file is of format 1 (an older sdeu), which does not record the scheme (-muscl_order, "
           "-muscl_limiter_k, -flux_entropy_fix, -farfield_vortex)";
  if (found.muscl_order != expected.muscl_order)
    return differs("-muscl_order", std::to_string(found.muscl_order), std::to_string(expected.muscl_order));
  if (!same(found.limiter_k, expected.limiter_k))
    return differs("-muscl_limiter_k", number(found.limiter_k), number(expected.limiter_k));
  if (!same(found.entropy_fix, expected.entropy_fix))
    return differs("-flux_entropy_fix", number(found.entropy_fix), number(expected.entropy_fix));
  if (found.farfield_vortex != expected.farfield_vortex)
    return differs("-farfield_vortex", found.farfield_vortex ? "true" : "false", expected.farfield_vortex ? "true" : "false");
  return "";
}

} // namespace sdeu
