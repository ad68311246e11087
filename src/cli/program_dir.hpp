// Directory of the running program, where its sibling programs (sdeu-real,
// sdeu-complex) live.
#pragma once

#include <string>
#include <unistd.h>

namespace sdeu {

inline std::string program_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = 0;
  const std::string p(buf);
  return p.substr(0, p.find_last_of('/'));
}

} // namespace sdeu
