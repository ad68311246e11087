// The GAF matrix Q(k_red) (N x N, any number of modes) between the computed
// reduced frequencies: a natural
// cubic spline through each complex entry (de Boor, A Practical Guide to
// Splines, Ch. IV; the tridiagonal system of the second derivatives), linear
// beyond the ends with the end slopes. The flutter solution needs Q at the
// reduced frequency of each eigenvalue (p-k) or on a fine k list (V-g).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "solvers/flutter_model.hpp"

namespace sdeu {

class GafTable {
 public:
  GafTable() = default;
  // k_red strictly increasing after sorting (duplicates throw), at least 2
  // points, all matrices of one square size
  GafTable(std::vector<double> k_red, std::vector<Eigen::MatrixXcd> gaf);
  template <class Alloc>
  GafTable(std::vector<double> k_red, const std::vector<Matrix2c, Alloc> &gaf)
      : GafTable(std::move(k_red), std::vector<Eigen::MatrixXcd>(gaf.begin(), gaf.end())) {}
  Eigen::MatrixXcd at(double k_red) const;
  Eigen::Index modes() const { return q_.empty() ? 0 : q_.front().rows(); }
  double k_min() const { return k_.front(); }
  double k_max() const { return k_.back(); }
  const std::vector<double> &k_list() const { return k_; }
  const std::vector<Eigen::MatrixXcd> &gaf_list() const { return q_; }

 private:
  std::vector<double> k_;
  std::vector<Eigen::MatrixXcd> q_, d2_; // values and second derivatives at the knots
};

// Reads sdeu's lfd_gaf.txt (columns k_red i j Re Im; the header names the
// modes) and returns the block of the named modes in that order, whatever
// order -lfd_modes gave (default: plunge, pitch, the typical section's).
// Throws std::runtime_error naming the file and what is missing.
GafTable read_gaf_file(const std::string &path, const std::vector<std::string> &modes = {"plunge", "pitch"});
// The same from the file's text (read by one MPI rank, sent to the others);
// `path` names it in the messages.
GafTable read_gaf_text(const std::string &text, const std::string &path,
                       const std::vector<std::string> &modes = {"plunge", "pitch"});

} // namespace sdeu
