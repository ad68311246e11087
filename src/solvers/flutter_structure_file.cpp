// The -flutter_structure reader (flutter_structure_file.hpp).
#include "solvers/flutter_structure_file.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace sdeu {

FlutterStructure read_flutter_structure(const std::string &path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("-flutter_structure: cannot read " + path);
  const std::string dir = path.find('/') == std::string::npos ? "" : path.substr(0, path.rfind('/') + 1);
  struct Mode {
    std::string name, lfd;
    double mass, frequency, damping;
  };
  std::vector<Mode> modes;
  std::vector<std::tuple<std::string, std::string, double, int>> couplings;
  double mu = -1;
  std::string line;
  int no = 0;
  auto bad = [&](const std::string &what) {
    throw std::runtime_error(path + ":" + std::to_string(no) + ": " + what + " in '" + line + "'");
  };
  while (std::getline(in, line)) {
    ++no;
    const std::string text = line.substr(0, line.find('#'));
    std::istringstream ls(text);
    std::string key;
    if (!(ls >> key)) continue;
    if (key == "mu") {
      if (!(ls >> mu) || !(mu > 0)) bad("mu must be a number > 0");
    } else if (key == "mode") {
      Mode m;
      if (!(ls >> m.name >> m.mass >> m.frequency >> m.damping >> m.lfd))
        bad("expected: mode NAME MASS FREQUENCY DAMPING LFD_MODE");
      if (!(m.mass > 0) || !(m.frequency > 0) || m.damping < 0) bad("mass and frequency must be > 0, damping >= 0");
      if (m.lfd.find(',') != std::string::npos) bad("an lfd mode may not contain ','");
      if (m.lfd.rfind("file:", 0) == 0 && m.lfd.size() > 5 && m.lfd[5] != '/') m.lfd = "file:" + dir + m.lfd.substr(5);
      for (const auto &o : modes)
        if (o.name == m.name) bad("mode " + m.name + " twice");
      modes.push_back(m);
    } else if (key == "coupling") {
      std::string a, b;
      double m;
      if (!(ls >> a >> b >> m)) bad("expected: coupling NAME1 NAME2 MASS");
      couplings.emplace_back(a, b, m, no);
    } else {
      bad("unknown keyword " + key + " (mu, mode, coupling)");
    }
    std::string extra;
    if (ls >> extra) bad("extra text '" + extra + "'");
  }
  if (mu < 0) throw std::runtime_error(path + ": no 'mu' line (the mass ratio)");
  if (modes.empty()) throw std::runtime_error(path + ": no 'mode' line");
  const int n = int(modes.size());
  FlutterStructure s;
  s.mu = mu;
  s.mass = Eigen::MatrixXcd::Zero(n, n), s.stiffness = Eigen::MatrixXcd::Zero(n, n);
  s.aero_scale = Eigen::VectorXd::Ones(n);
  std::map<std::string, int> index;
  for (int i = 0; i < n; ++i) {
    const Mode &m = modes[i];
    s.names.push_back(m.name), s.lfd_modes.push_back(m.lfd);
    s.mass(i, i) = m.mass;
    s.stiffness(i, i) = m.mass * m.frequency * m.frequency * std::complex<double>(1.0, m.damping);
    index[m.name] = i;
  }
  for (const auto &[a, b, m, at] : couplings) {
    if (!index.count(a) || !index.count(b) || a == b)
      throw std::runtime_error(path + ":" + std::to_string(at) + ": coupling of " + a + " and " + b +
                               ": two different modes defined by 'mode' lines");
    s.mass(index[a], index[b]) = s.mass(index[b], index[a]) = m;
  }
  Eigen::LLT<Eigen::MatrixXd> llt(s.mass.real());
  if (llt.info() != Eigen::Success) throw std::runtime_error(path + ": the generalized mass matrix is not positive definite");
  return s;
}

} // namespace sdeu
