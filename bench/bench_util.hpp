// What the bench programs share: the machine's name, and timing of a call.
#pragma once

#include <algorithm>
#include <chrono>
#include <fstream>
#include <string>

namespace sdeu::bench {

// mean seconds of one call of f over calls repeated for at least min_seconds
template <class F> double seconds_per_call(F &&f, double min_seconds = 0.5) {
  int n = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double t = 0.0;
  do {
    f();
    ++n;
    t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } while (t < min_seconds);
  return t / n;
}

// the best of three such means (a shared machine: the least disturbed)
template <class F> double best_of_three(F &&f, double min_seconds = 0.3) {
  double best = 1e30;
  for (int rep = 0; rep < 3; ++rep) best = std::min(best, seconds_per_call(f, min_seconds));
  return best;
}

inline std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

} // namespace sdeu::bench
