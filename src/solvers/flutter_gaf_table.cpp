// Natural cubic spline of the GAF entries and the lfd_gaf.txt reader.
#include "solvers/flutter_gaf_table.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace sdeu {

GafTable::GafTable(std::vector<double> k_red, std::vector<Eigen::MatrixXcd> gaf) {
  using Mat = Eigen::MatrixXcd;
  if (k_red.size() != gaf.size() || k_red.size() < 2)
    throw std::invalid_argument("GAF table: need at least 2 reduced frequencies (got " + std::to_string(k_red.size()) + ")");
  std::vector<std::size_t> order(k_red.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto i, auto j) { return k_red[i] < k_red[j]; });
  const Eigen::Index n_modes = gaf.front().rows();
  for (auto i : order) {
    if (gaf[i].rows() != n_modes || gaf[i].cols() != n_modes)
      throw std::invalid_argument("GAF table: a " + std::to_string(gaf[i].rows()) + " x " + std::to_string(gaf[i].cols()) +
                                  " matrix among " + std::to_string(n_modes) + " x " + std::to_string(n_modes) + " ones");
    k_.push_back(k_red[i]), q_.push_back(gaf[i]);
  }
  for (std::size_t i = 1; i < k_.size(); ++i)
    if (!(k_[i] > k_[i - 1])) throw std::invalid_argument("GAF table: reduced frequency " + std::to_string(k_[i]) + " twice");
  // natural spline: y''_0 = y''_n = 0; for interior i
  //   h_{i-1} y''_{i-1} + 2 (h_{i-1} + h_i) y''_i + h_i y''_{i+1} = 6 (s_i - s_{i-1})
  const std::size_t n = k_.size();
  const Mat zero = Mat::Zero(n_modes, n_modes);
  d2_.assign(n, zero);
  if (n < 3) return;
  std::vector<double> diag(n, 1.0), up(n, 0.0), low(n, 0.0);
  std::vector<Mat> rhs(n, zero);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = k_[i] - k_[i - 1], h1 = k_[i + 1] - k_[i];
    low[i] = h0, diag[i] = 2.0 * (h0 + h1), up[i] = h1;
    rhs[i] = 6.0 * ((q_[i + 1] - q_[i]) / h1 - (q_[i] - q_[i - 1]) / h0);
  }
  for (std::size_t i = 1; i < n; ++i) { // Thomas algorithm
    const double w = low[i] / diag[i - 1];
    diag[i] -= w * up[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  d2_[n - 1] = rhs[n - 1] / diag[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) d2_[i] = (rhs[i] - up[i] * d2_[i + 1]) / diag[i];
}

Eigen::MatrixXcd GafTable::at(double k) const {
  using Mat = Eigen::MatrixXcd;
  const std::size_t n = k_.size();
  if (k <= k_.front() || k >= k_.back()) { // linear, with the spline's end slope
    const bool lo = k <= k_.front();
    const std::size_t i = lo ? 0 : n - 2;
    const double h = k_[i + 1] - k_[i];
    const Mat curv = lo ? Mat(2.0 * d2_[i] + d2_[i + 1]) : Mat(-(d2_[i] + 2.0 * d2_[i + 1]));
    const Mat slope = (q_[i + 1] - q_[i]) / h - h / 6.0 * curv;
    return lo ? Mat(q_.front() + (k - k_.front()) * slope) : Mat(q_.back() + (k - k_.back()) * slope);
  }
  const std::size_t i = std::upper_bound(k_.begin(), k_.end(), k) - k_.begin() - 1;
  const double h = k_[i + 1] - k_[i], t = (k - k_[i]) / h, s = 1.0 - t;
  return s * q_[i] + t * q_[i + 1] + (h * h / 6.0) * ((s * s * s - s) * d2_[i] + (t * t * t - t) * d2_[i + 1]);
}

GafTable read_gaf_file(const std::string &path, const std::vector<std::string> &modes) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  return read_gaf_text(text.str(), path, modes);
}

GafTable read_gaf_text(const std::string &text, const std::string &path, const std::vector<std::string> &modes) {
  std::istringstream in(text);
  const int n = int(modes.size());
  std::string line;
  std::vector<int> index(n, -1); // the file's index of each wanted mode
  std::map<double, Eigen::MatrixXcd> by_k;
  std::map<double, int> seen;
  while (std::getline(in, line)) {
    if (line.rfind("# columns:", 0) == 0) {
      const auto at = line.find("modes:");
      std::istringstream ms(at == std::string::npos ? "" : line.substr(at + 6));
      std::string tok;
      while (ms >> tok) {
        const auto eq = tok.find('=');
        if (eq == std::string::npos) continue;
        const int idx = std::stoi(tok.substr(0, eq));
        const std::string name = tok.substr(eq + 1);
        for (int m = 0; m < n; ++m)
          if (name == modes[m]) index[m] = idx;
      }
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    double k, re, im;
    int i, j;
    if (!(ls >> k >> i >> j >> re >> im)) throw std::runtime_error(path + ": bad line '" + line + "'");
    for (int m = 0; m < n; ++m)
      if (index[m] < 0) throw std::runtime_error(path + ": mode " + modes[m] + " is not in the file (-lfd_modes)");
    const int r = int(std::find(index.begin(), index.end(), i) - index.begin());
    const int c = int(std::find(index.begin(), index.end(), j) - index.begin());
    if (r >= n || c >= n) continue;
    auto it = by_k.emplace(k, Eigen::MatrixXcd::Zero(n, n)).first;
    it->second(r, c) = {re, im};
    ++seen[k];
  }
  std::vector<double> ks;
  std::vector<Eigen::MatrixXcd> qs;
  for (const auto &e : by_k) {
    if (seen[e.first] != n * n)
      throw std::runtime_error(path + ": k_red " + std::to_string(e.first) + " lacks entries of the modes' block");
    ks.push_back(e.first), qs.push_back(e.second);
  }
  return GafTable(ks, qs);
}

} // namespace sdeu
