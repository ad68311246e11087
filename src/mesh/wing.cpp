// Planform file reader and linear loft of the sections; conventions in wing.hpp.
#include "mesh/wing.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>

#include "mesh/grid_factory.hpp"
#include "mesh/number_text.hpp"

namespace sdeu {

namespace {

bool file_exists(const std::string &p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string directory_of(const std::string &path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

bool is_builtin_section(const std::string &spec) {
  std::string low = spec;
  for (char &c : low) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (low == "naca64a010") return true;
  return low.size() == 8 && low.compare(0, 4, "naca") == 0 &&
         std::all_of(low.begin() + 4, low.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

// Biconvex parabolic arc z = ±2τx(1−x) (as the H-grid's, hgrid.hpp): sharp
// leading and trailing edges, the leading edge a spline break.
AirfoilGeometry parabolic_section(const std::string &spec, double tau) {
  const int K = kWingSectionPoints;
  std::vector<double> x, z;
  for (int k = K; k >= 0; --k) {
    const double xs = 0.5 * (1.0 - std::cos(M_PI * k / K));
    x.push_back(xs);
    z.push_back(-2.0 * tau * xs * (1.0 - xs));
  }
  for (int k = 1; k <= K; ++k) {
    const double xs = 0.5 * (1.0 - std::cos(M_PI * k / K));
    x.push_back(xs);
    z.push_back(2.0 * tau * xs * (1.0 - xs));
  }
  return airfoil_from_points(spec, std::move(x), std::move(z), {K}, K);
}

// The section shape of one planform line (Selig paths relative to the file).
AirfoilGeometry station_shape(const std::string &spec, const std::string &wing_file, const std::string &data_dir) {
  double tau = 0.0;
  if (is_parabolic_arc(spec, &tau)) return parabolic_section(spec, tau);
  if (is_builtin_section(spec)) return make_airfoil(spec, true, data_dir);
  const std::string path = !spec.empty() && spec[0] == '/' ? spec : directory_of(wing_file) + "/" + spec;
  if (!file_exists(path)) throw std::runtime_error("unknown section '" + spec + "' (no such file " + path + ")");
  return make_airfoil(path, true, data_dir);
}

// Parameter s in [lo, hi] where the monotone x(s) of the geometry equals xt.
double solve_for_x(const AirfoilGeometry &g, double lo, double hi, double xt) {
  const bool increasing = g.point(hi)[0] > g.point(lo)[0];
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double m = 0.5 * (lo + hi);
    ((g.point(m)[0] < xt) == increasing ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

} // namespace

double Wing::planform_area() const {
  double a = 0.0;
  for (std::size_t n = 0; n + 1 < stations.size(); ++n)
    a += 0.5 * (stations[n].chord + stations[n + 1].chord) * (stations[n + 1].y - stations[n].y);
  return a;
}

ResampledSection resample_section(const AirfoilGeometry &g, int K) {
  // leading edge: the smallest x of the spline (dense samples, then golden section)
  const int M = 20000;
  int best = 0;
  for (int m = 1; m <= M; ++m)
    if (g.point(double(m) / M)[0] < g.point(double(best) / M)[0]) best = m;
  double a = std::max(0.0, double(best - 1) / M), b = std::min(1.0, double(best + 1) / M);
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 100 && b - a > 1e-15; ++it) {
    const double c = b - r * (b - a), d = a + r * (b - a);
    (g.point(c)[0] < g.point(d)[0] ? b : a) = (g.point(c)[0] < g.point(d)[0] ? d : c);
  }
  const double s_le = 0.5 * (a + b);
  // each surface single-valued in x: x monotone on the samples
  for (int m = 1; m <= M; ++m) {
    const double s0 = double(m - 1) / M, s1 = double(m) / M;
    if (s1 <= s_le ? g.point(s1)[0] > g.point(s0)[0] + 1e-12 : s0 >= s_le && g.point(s1)[0] < g.point(s0)[0] - 1e-12)
      throw std::runtime_error("section '" + g.name + "': surface not single-valued in x near x = " +
                               number_text(g.point(s0)[0]) + ", z = " + number_text(g.point(s0)[1]));
  }
  const auto le = g.point(s_le);
  const double x0 = le[0], x1 = g.te_x;
  ResampledSection out;
  out.xl.resize(K + 1);
  out.zl.resize(K + 1);
  out.xu.resize(K + 1);
  out.zu.resize(K + 1);
  for (int k = 0; k <= K; ++k) {
    const double xt = x0 + (x1 - x0) * 0.5 * (1.0 - std::cos(M_PI * k / K));
    if (k == 0 || k == K) { // shared end points, bit-identical on both surfaces
      out.xl[k] = out.xu[k] = k == 0 ? x0 : x1;
      out.zl[k] = out.zu[k] = k == 0 ? le[1] : g.te_y;
      continue;
    }
    const auto pl = g.point(solve_for_x(g, 0.0, s_le, xt)), pu = g.point(solve_for_x(g, s_le, 1.0, xt));
    out.xl[k] = pl[0];
    out.zl[k] = pl[1];
    out.xu[k] = pu[0];
    out.zu[k] = pu[1];
  }
  return out;
}

AirfoilGeometry section_geometry(const std::string &name, const ResampledSection &r, double twist_deg) {
  const int K = int(r.xl.size()) - 1;
  const double t = twist_deg * M_PI / 180.0, c = std::cos(t), s = std::sin(t);
  std::vector<double> x, z;
  // nose up = clockwise in the x–z plane about the leading edge (as pitch_grid)
  auto push = [&](double px, double pz) {
    x.push_back(c * px + s * pz);
    z.push_back(-s * px + c * pz);
  };
  for (int k = K; k >= 0; --k) push(r.xl[k], r.zl[k]);
  for (int k = 1; k <= K; ++k) push(r.xu[k], r.zu[k]);
  return airfoil_from_points(name, std::move(x), std::move(z), {}, K);
}

Wing read_wing(const std::string &path, const std::string &data_dir) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("wing file '" + path + "': cannot open");
  Wing w;
  w.file = path;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string where = "wing file '" + path + "' line " + std::to_string(lineno) + ": ";
    const std::size_t hash = line.find('#');
    std::istringstream ls(hash == std::string::npos ? line : line.substr(0, hash));
    std::vector<std::string> f;
    for (std::string tok; ls >> tok;) f.push_back(tok);
    if (f.empty()) continue;
    if (f.size() != 6)
      throw std::runtime_error(where + "expected 6 fields 'y x_le z_le chord twist_deg section', got " +
                               std::to_string(f.size()) + " in '" + line + "'");
    WingStation st;
    double *vals[5] = {&st.y, &st.x_le, &st.z_le, &st.chord, &st.twist_deg};
    const char *names[5] = {"y", "x_le", "z_le", "chord", "twist_deg"};
    for (int v = 0; v < 5; ++v) {
      std::size_t used = 0;
      try {
        *vals[v] = std::stod(f[v], &used);
      } catch (const std::exception &) {
        used = 0;
      }
      if (used != f[v].size() || !std::isfinite(*vals[v]))
        throw std::runtime_error(where + names[v] + " '" + f[v] + "' is not a number");
    }
    st.section = f[5];
    st.line = lineno;
    if (w.stations.empty() && st.y != 0.0)
      throw std::runtime_error(where + "the first station is the root, y = " + f[0] + " must be 0 (symmetry plane)");
    if (!w.stations.empty() && !(st.y > w.stations.back().y))
      throw std::runtime_error(where + "y = " + f[0] + " does not increase (previous station y = " +
                               number_text(w.stations.back().y) + ")");
    if (!(st.chord > 0.0)) throw std::runtime_error(where + "chord " + f[3] + " <= 0");
    if (!(std::abs(st.twist_deg) < 45.0)) throw std::runtime_error(where + "twist_deg " + f[4] + " not in (-45, 45)");
    try {
      st.shape = resample_section(station_shape(st.section, path, data_dir));
    } catch (const std::exception &e) {
      throw std::runtime_error(where + "section '" + st.section + "': " + e.what());
    }
    w.stations.push_back(std::move(st));
  }
  if (w.stations.size() < 2)
    throw std::runtime_error("wing file '" + path + "': " + std::to_string(w.stations.size()) +
                             " stations, need at least 2 (root and tip)");
  return w;
}

WingSection wing_section_at(const Wing &w, double y) {
  y = std::clamp(y, 0.0, w.semispan());
  std::size_t a = 0;
  while (a + 2 < w.stations.size() && y > w.stations[a + 1].y) ++a;
  const WingStation &A = w.stations[a], &B = w.stations[a + 1];
  const double t = (y - A.y) / (B.y - A.y), u = 1.0 - t;
  // exact at the stations: no round-off from u + t
  auto mix = [&](double va, double vb) { return t == 0.0 ? va : t == 1.0 ? vb : u * va + t * vb; };
  WingSection s;
  s.y = y;
  s.x_le = mix(A.x_le, B.x_le);
  s.z_le = mix(A.z_le, B.z_le);
  s.chord = mix(A.chord, B.chord);
  s.twist_deg = mix(A.twist_deg, B.twist_deg);
  ResampledSection r = A.shape;
  for (std::size_t k = 0; k < r.xl.size(); ++k) {
    r.xl[k] = mix(A.shape.xl[k], B.shape.xl[k]);
    r.zl[k] = mix(A.shape.zl[k], B.shape.zl[k]);
    r.xu[k] = mix(A.shape.xu[k], B.shape.xu[k]);
    r.zu[k] = mix(A.shape.zu[k], B.shape.zu[k]);
  }
  std::ostringstream name;
  name << "wing section y = " << y;
  s.shape = section_geometry(name.str(), r, s.twist_deg);
  return s;
}

} // namespace sdeu
