// The GAF matrix Q(k_red) between the computed reduced frequencies: a natural
// cubic spline through each complex entry (de Boor, A Practical Guide to
// Splines, Ch. IV; the tridiagonal system of the second derivatives), linear
// beyond the ends with the end slopes. The flutter solution needs Q at the
// reduced frequency of each eigenvalue (p-k) or on a fine k list (V-g).
#pragma once

#include <string>
#include <vector>

#include "solvers/flutter_model.hpp"

namespace sdeu {

class GafTable {
 public:
  GafTable() = default;
  // k_red strictly increasing after sorting (duplicates throw), at least 2 points
  GafTable(std::vector<double> k_red, std::vector<Matrix2c> gaf);
  Matrix2c at(double k_red) const;
  double k_min() const { return k_.front(); }
  double k_max() const { return k_.back(); }
  const std::vector<double> &k_list() const { return k_; }
  const std::vector<Matrix2c> &gaf_list() const { return q_; }

 private:
  std::vector<double> k_;
  std::vector<Matrix2c> q_, d2_; // values and second derivatives at the knots
};

// Reads sdeu's lfd_gaf.txt (columns k_red i j Re Im; the header names the
// modes) and returns the (plunge, pitch) block, whatever order -lfd_modes gave.
// Throws std::runtime_error naming the file and what is missing.
GafTable read_gaf_file(const std::string &path);

} // namespace sdeu
