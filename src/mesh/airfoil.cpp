// Airfoil geometry: cubic splines, NACA 4-digit and 64A010 sections, Selig
// files. Method and conventions: see airfoil.hpp.
#include "mesh/airfoil.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace sdeu {

namespace {

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// Thomas algorithm for a tridiagonal system (a: sub, b: diagonal, c: super).
std::vector<double> solve_tridiagonal(std::vector<double> a, std::vector<double> b, std::vector<double> c,
                                      std::vector<double> r) {
  const std::size_t n = b.size();
  for (std::size_t i = 1; i < n; ++i) {
    const double w = a[i] / b[i - 1];
    b[i] -= w * c[i - 1];
    r[i] -= w * r[i - 1];
  }
  r[n - 1] /= b[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) r[i] = (r[i] - c[i] * r[i + 1]) / b[i];
  return r;
}

constexpr int kHalfPoints = 400; // intervals per surface of analytic shapes: 801 points

} // namespace

// ---------------------------------------------------------------- CubicSpline

CubicSpline::CubicSpline(std::vector<double> t, std::vector<double> v, End end)
    : t_(std::move(t)), v_(std::move(v)) {
  const std::size_t n = t_.size();
  if (n < 2 || v_.size() != n)
    throw std::runtime_error("CubicSpline: need >= 2 knots and as many values, got " + std::to_string(n) +
                             " knots and " + std::to_string(v_.size()) + " values");
  for (std::size_t k = 0; k + 1 < n; ++k)
    if (!(t_[k + 1] > t_[k]))
      throw std::runtime_error("CubicSpline: knots not strictly increasing at index " + std::to_string(k + 1) +
                               " (t = " + num(t_[k + 1]) + " after " + num(t_[k]) + ")");
  m_.assign(n, 0.0);
  if (n == 2) return;
  std::vector<double> h(n - 1), d(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    h[k] = t_[k + 1] - t_[k];
    d[k] = (v_[k + 1] - v_[k]) / h[k];
  }
  if (n == 3 && end == End::NotAKnot) { // one parabola through the three points
    m_.assign(3, 2.0 * (d[1] - d[0]) / (h[0] + h[1]));
    return;
  }
  // Interior equations for m_1..m_{n-2}:
  // h_{k-1} m_{k-1} + 2(h_{k-1}+h_k) m_k + h_k m_{k+1} = 6(d_k − d_{k-1}).
  const std::size_t nu = n - 2;
  std::vector<double> a(nu), b(nu), c(nu), r(nu);
  for (std::size_t q = 0; q < nu; ++q) {
    const std::size_t k = q + 1;
    a[q] = h[k - 1];
    b[q] = 2.0 * (h[k - 1] + h[k]);
    c[q] = h[k];
    r[q] = 6.0 * (d[k] - d[k - 1]);
  }
  if (end == End::NotAKnot) {
    // m_0 = ((h0+h1) m_1 − h0 m_2)/h1 (third derivative continuous at t_1),
    // and the mirror condition at t_{n-2}, substituted into the end rows.
    const double h0 = h[0], h1 = h[1];
    b[0] += h0 * (h0 + h1) / h1;
    c[0] -= h0 * h0 / h1;
    const double hl = h[n - 2], hm = h[n - 3];
    b[nu - 1] += hl * (hl + hm) / hm;
    a[nu - 1] -= hl * hl / hm;
  }
  const std::vector<double> mi = solve_tridiagonal(a, b, c, r);
  for (std::size_t q = 0; q < nu; ++q) m_[q + 1] = mi[q];
  if (end == End::NotAKnot) {
    m_[0] = ((h[0] + h[1]) * m_[1] - h[0] * m_[2]) / h[1];
    m_[n - 1] = ((h[n - 2] + h[n - 3]) * m_[n - 2] - h[n - 2] * m_[n - 3]) / h[n - 3];
  }
}

std::size_t CubicSpline::interval(double t) const {
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  std::size_t k = it == t_.begin() ? 0 : std::size_t(it - t_.begin()) - 1;
  return std::min(k, t_.size() - 2);
}

double CubicSpline::value(double t) const {
  t = std::clamp(t, t_.front(), t_.back());
  const std::size_t k = interval(t);
  const double h = t_[k + 1] - t_[k], A = (t_[k + 1] - t) / h, B = 1.0 - A;
  return A * v_[k] + B * v_[k + 1] + ((A * A * A - A) * m_[k] + (B * B * B - B) * m_[k + 1]) * h * h / 6.0;
}

double CubicSpline::derivative(double t) const {
  t = std::clamp(t, t_.front(), t_.back());
  const std::size_t k = interval(t);
  const double h = t_[k + 1] - t_[k], A = (t_[k + 1] - t) / h, B = 1.0 - A;
  return (v_[k + 1] - v_[k]) / h - (3 * A * A - 1) / 6.0 * h * m_[k] + (3 * B * B - 1) / 6.0 * h * m_[k + 1];
}

// ------------------------------------------------------------ AirfoilGeometry

namespace {
std::size_t run_of(const AirfoilGeometry &g, double s) {
  std::size_t r = 0;
  while (r + 1 < g.spline_x.size() && s > g.s[g.breaks[r + 1]]) ++r;
  return r;
}
} // namespace

std::array<double, 2> AirfoilGeometry::point(double sv) const {
  sv = std::clamp(sv, 0.0, 1.0);
  const std::size_t r = run_of(*this, sv);
  return {spline_x[r].value(sv), spline_y[r].value(sv)};
}

std::array<double, 2> AirfoilGeometry::tangent(double sv) const {
  sv = std::clamp(sv, 0.0, 1.0);
  const std::size_t r = run_of(*this, sv);
  return {spline_x[r].derivative(sv), spline_y[r].derivative(sv)};
}

AirfoilGeometry airfoil_from_points(std::string name, std::vector<double> x, std::vector<double> y,
                                    std::vector<int> breaks, int le_index) {
  const std::size_t n = x.size();
  if (n < 4 || y.size() != n)
    throw std::runtime_error("airfoil '" + name + "': need >= 4 points with x and y, got " + std::to_string(n));
  const double gap = std::hypot(x.back() - x.front(), y.back() - y.front());
  if (gap > 1e-12)
    throw std::runtime_error("airfoil '" + name + "': point list not closed, first/last points " + num(gap) +
                             " apart");
  x.back() = x.front();
  y.back() = y.front();
  AirfoilGeometry g;
  g.name = std::move(name);
  g.s.assign(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    const double ds = std::hypot(x[k] - x[k - 1], y[k] - y[k - 1]);
    if (!(ds > 0.0))
      throw std::runtime_error("airfoil '" + g.name + "': repeated point " + std::to_string(k) + " (" + num(x[k]) +
                               ", " + num(y[k]) + ")");
    g.s[k] = g.s[k - 1] + ds;
  }
  g.length = g.s.back();
  for (double &v : g.s) v /= g.length;
  g.s.back() = 1.0;
  breaks.push_back(0);
  breaks.push_back(int(n) - 1);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  if (breaks.front() < 0 || breaks.back() > int(n) - 1)
    throw std::runtime_error("airfoil '" + g.name + "': spline break index out of range");
  g.breaks = breaks;
  for (std::size_t r = 0; r + 1 < breaks.size(); ++r) {
    const auto b0 = g.s.begin() + breaks[r], b1 = g.s.begin() + breaks[r + 1] + 1;
    std::vector<double> t(b0, b1);
    g.spline_x.emplace_back(t, std::vector<double>(x.begin() + breaks[r], x.begin() + breaks[r + 1] + 1));
    g.spline_y.emplace_back(t, std::vector<double>(y.begin() + breaks[r], y.begin() + breaks[r + 1] + 1));
  }
  if (le_index < 0) le_index = int(std::min_element(x.begin(), x.end()) - x.begin());
  if (le_index >= int(n)) throw std::runtime_error("airfoil '" + g.name + "': le_index " + std::to_string(le_index));
  g.s_le = g.s[le_index];
  g.te_x = x.front();
  g.te_y = y.front();
  g.sharp_te = g.breaks.size() == 2;
  g.x = std::move(x);
  g.y = std::move(y);
  return g;
}

// ------------------------------------------------------------------- shapes

double naca4_thickness_shape(double x) {
  return 0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x - 0.1015 * x * x * x * x;
}

double naca4_closure_x() {
  // Newton from x = 1, safeguarded by the bracket [1, 1.1] (f(1) > 0 > f(1.1)).
  double lo = 1.0, hi = 1.1, x = 1.0;
  for (int it = 0; it < 100; ++it) {
    const double f = naca4_thickness_shape(x);
    if (f > 0) lo = x; else hi = x;
    const double df = 0.2969 / (2 * std::sqrt(x)) - 0.1260 - 0.7032 * x + 0.8529 * x * x - 0.4060 * x * x * x;
    double xn = x - f / df;
    if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
    if (std::abs(xn - x) < 1e-15) return xn;
    x = xn;
  }
  return x;
}

namespace {

// Closed list from a half-thickness/camber description sampled at x_k
// (k = 0..K, x_0 = 0 the LE, x_K the TE): lower surface TE → LE, then upper
// LE → TE. surf(x) returns {x_u, y_u, x_l, y_l}. Blunt: base midpoint added at
// both ends, breaks at the base corners.
AirfoilGeometry from_sections(const std::string &name, const std::vector<double> &xs,
                              const std::function<std::array<double, 4>(double)> &surf, bool close_sharp) {
  const int K = int(xs.size()) - 1;
  std::vector<std::array<double, 4>> p(K + 1);
  for (int k = 0; k <= K; ++k) p[k] = surf(xs[k]);
  std::vector<double> x, y;
  std::vector<int> breaks;
  const double mx = 0.5 * (p[K][0] + p[K][2]), my = 0.5 * (p[K][1] + p[K][3]);
  if (close_sharp) { // make the TE point exactly one point
    p[K] = {mx, my, mx, my};
  } else {
    x.push_back(mx);
    y.push_back(my);
    breaks.push_back(1);
  }
  for (int k = K; k >= 0; --k) { x.push_back(p[k][2]); y.push_back(p[k][3]); }
  const int le = int(x.size()) - 1;
  for (int k = 1; k <= K; ++k) { x.push_back(p[k][0]); y.push_back(p[k][1]); }
  if (!close_sharp) {
    breaks.push_back(int(x.size()) - 1);
    x.push_back(mx);
    y.push_back(my);
  }
  return airfoil_from_points(name, std::move(x), std::move(y), breaks, le);
}

std::vector<double> cosine_x(double xmax) {
  std::vector<double> xs(kHalfPoints + 1);
  for (int k = 0; k <= kHalfPoints; ++k) xs[k] = 0.5 * xmax * (1.0 - std::cos(M_PI * k / kHalfPoints));
  xs[0] = 0.0;
  xs[kHalfPoints] = xmax;
  return xs;
}

AirfoilGeometry make_naca4(const std::string &spec, int M, int P, int TT, bool sharp) {
  const double m = M / 100.0, p = P / 10.0, t = TT / 100.0;
  if (TT == 0) throw std::runtime_error("airfoil '" + spec + "': thickness digits '00' (t = 0)");
  if (M != 0 && P == 0) throw std::runtime_error("airfoil '" + spec + "': camber " + std::to_string(M) +
                                                 "% with camber position digit 0");
  const double xc = sharp ? naca4_closure_x() : 1.0;
  auto surf = [=](double x) -> std::array<double, 4> {
    const double yt = 5.0 * t * naca4_thickness_shape(x);
    double yc = 0.0, dyc = 0.0;
    if (M != 0) {
      if (x < p) { yc = m / (p * p) * (2 * p * x - x * x); dyc = 2 * m / (p * p) * (p - x); }
      else { yc = m / ((1 - p) * (1 - p)) * (1 - 2 * p + 2 * p * x - x * x); dyc = 2 * m / ((1 - p) * (1 - p)) * (p - x); }
    }
    const double th = std::atan(dyc), sn = std::sin(th), cs = std::cos(th);
    return {x - yt * sn, yc + yt * cs, x + yt * sn, yc - yt * cs};
  };
  return from_sections(spec, cosine_x(xc), surf, sharp);
}

struct Row { double a, b; };

// Numeric "a b" rows of a text file; '#' lines and blank lines skipped; the
// first skip_first non-comment lines are skipped (a Selig name line).
std::vector<Row> read_rows(const std::string &path, int skip_first) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("airfoil file '" + path + "': cannot open");
  std::vector<Row> rows;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::size_t f = line.find_first_not_of(" \t\r");
    if (f == std::string::npos || line[f] == '#') continue;
    if (skip_first > 0) { --skip_first; continue; }
    std::istringstream ls(line);
    Row r;
    std::string rest;
    if (!(ls >> r.a >> r.b) || (ls >> rest) || !std::isfinite(r.a) || !std::isfinite(r.b))
      throw std::runtime_error("airfoil file '" + path + "' line " + std::to_string(lineno) +
                               ": expected two numbers 'x y', got '" + line + "'");
    rows.push_back(r);
  }
  if (skip_first > 0) throw std::runtime_error("airfoil file '" + path + "': empty (no name line)");
  if (rows.size() < 10)
    throw std::runtime_error("airfoil file '" + path + "' line " + std::to_string(lineno) + ": only " +
                             std::to_string(rows.size()) + " points, need at least 10");
  return rows;
}

AirfoilGeometry make_naca64a010(const std::string &data_dir, bool sharp) {
  const std::string path = data_dir + "/naca64a010.dat";
  const std::vector<Row> rows = read_rows(path, 0);
  std::vector<double> u, yv;
  for (const Row &r : rows) {
    if (r.a < 0 || r.a > 100) throw std::runtime_error("airfoil file '" + path + "': x_percent " + num(r.a) + " outside [0,100]");
    u.push_back(std::sqrt(r.a / 100.0));
    yv.push_back(r.b / 100.0);
  }
  if (u.front() != 0.0 || u.back() != 1.0)
    throw std::runtime_error("airfoil file '" + path + "': ordinates must run from x = 0 to x = 100, got " +
                             num(u.front() * u.front() * 100) + " to " + num(u.back() * u.back() * 100));
  const CubicSpline half(u, yv); // throws on non-increasing x
  const double yte = yv.back();
  auto surf = [&](double x) -> std::array<double, 4> {
    double yt = half.value(std::sqrt(std::max(x, 0.0)));
    if (sharp) yt -= x * yte;
    return {x, yt, x, -yt};
  };
  return from_sections("naca64a010", cosine_x(1.0), surf, sharp);
}

AirfoilGeometry make_selig(const std::string &path, bool sharp) {
  const std::vector<Row> rows = read_rows(path, 1);
  std::vector<double> x, y;
  for (const Row &r : rows)
    if (x.empty() || r.a != x.back() || r.b != y.back()) { x.push_back(r.a); y.push_back(r.b); }
  if (x.size() < 10)
    throw std::runtime_error("airfoil file '" + path + "': only " + std::to_string(x.size()) + " distinct points");
  // Wanted: TE → lower → LE → upper → TE, clockwise (negative signed area).
  std::reverse(x.begin(), x.end());
  std::reverse(y.begin(), y.end());
  double area2 = 0.0;
  for (std::size_t k = 0; k + 1 < x.size(); ++k) area2 += x[k] * y[k + 1] - x[k + 1] * y[k];
  area2 += x.back() * y.front() - x.front() * y.back();
  if (area2 > 0) { std::reverse(x.begin(), x.end()); std::reverse(y.begin(), y.end()); }
  const std::size_t n = x.size(), le = std::size_t(std::min_element(x.begin(), x.end()) - x.begin());
  if (le == 0 || le == n - 1)
    throw std::runtime_error("airfoil file '" + path + "': smallest x at the first/last point (not Selig order)");
  const double mx = 0.5 * (x.front() + x.back()), my = 0.5 * (y.front() + y.back());
  const double gap = std::hypot(x.back() - x.front(), y.back() - y.front());
  const std::string name = path;
  if (gap <= 1e-12) {
    x.back() = x.front(); y.back() = y.front();
    return airfoil_from_points(name, x, y, {}, int(le));
  }
  if (sharp) { // ramp the offset of each TE point from the base midpoint to 0 at the LE
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t e = k <= le ? 0 : n - 1;
      const double w = std::clamp((x[k] - x[le]) / (x[e] - x[le]), 0.0, 1.0);
      const double dx = x[e] - mx, dy = y[e] - my;
      if (k != e) { x[k] -= w * dx; y[k] -= w * dy; }
    }
    x.front() = x.back() = mx;
    y.front() = y.back() = my;
    return airfoil_from_points(name, x, y, {}, int(le));
  }
  x.insert(x.begin(), mx); y.insert(y.begin(), my);
  x.push_back(mx); y.push_back(my);
  return airfoil_from_points(name, x, y, {1, int(n)}, int(le) + 1);
}

} // namespace

AirfoilGeometry make_airfoil(const std::string &spec, bool sharp_trailing_edge, const std::string &data_dir) {
  std::string low = spec;
  for (char &c : low) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (low == "naca64a010") return make_naca64a010(data_dir, sharp_trailing_edge);
  if (low.size() == 8 && low.compare(0, 4, "naca") == 0 &&
      std::all_of(low.begin() + 4, low.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
    return make_naca4(low, low[4] - '0', low[5] - '0', std::stoi(low.substr(6)), sharp_trailing_edge);
  if (spec.empty()) throw std::runtime_error("airfoil spec is empty");
  return make_selig(spec, sharp_trailing_edge);
}

} // namespace sdeu
