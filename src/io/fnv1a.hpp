// FNV-1a, 64 bit (Fowler, Noll, Vo): a fast non-cryptographic hash that names
// the contents of a grid or an input file in a signature line.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

namespace sdeu {

struct Fnv1a {
  std::uint64_t h = 14695981039346656037ull;
  void byte(unsigned char b) { h = (h ^ b) * 1099511628211ull; }
  void u64(std::uint64_t v) { for (int s = 0; s < 64; s += 8) byte((unsigned char)(v >> s)); }
  void real(double d) { std::uint64_t v; std::memcpy(&v, &d, sizeof v); u64(v); }
  void bytes(const std::string &s) { for (unsigned char c : s) byte(c); }
};

} // namespace sdeu
