// C-grid generator: size-field surface distribution, algebraic (two-boundary
// transfinite with a wall-normal term) initial grid, TTM elliptic smoothing.
// Method, index layout and choices: see cgrid.hpp.
#include "mesh/cgrid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "mesh/elliptic.hpp"

namespace sdeu {

namespace {

std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

void require(bool ok, const std::string &what) {
  if (!ok) throw std::runtime_error("make_c_grid: " + what);
}

// Surface parameters s_0 = 0 < ... < s_n = 1 of the airfoil nodes.
std::vector<double> surface_distribution(const AirfoilGeometry &g, int n, const CGridOptions &o) {
  // Forced nodes: ends, spline breaks (blunt-TE corners), the leading edge.
  std::vector<double> forced{0.0, 1.0, g.s_le};
  for (int b : g.breaks) forced.push_back(g.s[b]);
  std::sort(forced.begin(), forced.end());
  forced.erase(std::unique(forced.begin(), forced.end()), forced.end());
  // Fine samples of s (uniform plus the forced points) and the distances.
  const int M = 20000;
  std::vector<double> s;
  for (int k = 0; k <= M; ++k) s.push_back(double(k) / M);
  s.insert(s.end(), forced.begin(), forced.end());
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  const std::size_t K = s.size();
  const double L = g.length;
  std::vector<double> dle(K), dte(K), dband(K, 1e300);
  const bool band = o.band_x0 >= 0;
  for (std::size_t k = 0; k < K; ++k) {
    dle[k] = std::abs(s[k] - g.s_le) * L;
    dte[k] = std::min(s[k], 1.0 - s[k]) * L;
    if (band) {
      const double x = g.point(s[k])[0];
      if (x >= o.band_x0 && x <= o.band_x1) dband[k] = 0.0;
    }
  }
  if (band) { // distance along the surface to the band: two passes
    for (std::size_t k = 1; k < K; ++k) dband[k] = std::min(dband[k], dband[k - 1] + (s[k] - s[k - 1]) * L);
    for (std::size_t k = K - 1; k-- > 0;) dband[k] = std::min(dband[k], dband[k + 1] + (s[k + 1] - s[k]) * L);
  }
  // Cumulative ∫ ds/h for growth rate gr.
  std::vector<double> cum(K, 0.0);
  auto integrate = [&](double gr) {
    auto h = [&](std::size_t k) {
      double v = std::min(o.le_spacing + gr * dle[k], o.te_spacing + gr * dte[k]);
      if (band) v = std::min(v, o.band_spacing + gr * dband[k]);
      return v;
    };
    double hp = h(0);
    for (std::size_t k = 1; k < K; ++k) {
      const double hk = h(k);
      cum[k] = cum[k - 1] + 0.5 * (s[k] - s[k - 1]) * L * (1 / hp + 1 / hk);
      hp = hk;
    }
    return cum.back();
  };
  const double gmax = 0.5; // growth ≈ ratio of neighbouring cells − 1
  double glo = 0.0, ghi = gmax;
  if (integrate(glo) <= n) ghi = glo; // more cells than needed at g = 0: uniform, finer than asked
  else if (integrate(ghi) > n)
    throw std::runtime_error("make_c_grid: the surface spacings (le_spacing " + num(o.le_spacing) + ", te_spacing " +
                             num(o.te_spacing) + (band ? ", band_spacing " + num(o.band_spacing) : std::string()) +
                             ") need " + std::to_string(int(std::ceil(integrate(ghi)))) +
                             " surface cells at a growth ratio of 1.5; ni - 2*ni_wake = " + std::to_string(n));
  else
    for (int it = 0; it < 200 && ghi - glo > 1e-12 * ghi; ++it) {
      const double gm = 0.5 * (glo + ghi);
      (integrate(gm) > n ? glo : ghi) = gm;
    }
  integrate(0.5 * (glo + ghi));
  // Cells per piece between forced nodes: largest remainder, at least 1.
  const std::size_t P = forced.size() - 1;
  std::vector<std::size_t> kf(P + 1);
  for (std::size_t p = 0; p <= P; ++p) kf[p] = std::size_t(std::lower_bound(s.begin(), s.end(), forced[p]) - s.begin());
  std::vector<double> want(P);
  std::vector<int> cnt(P);
  for (std::size_t p = 0; p < P; ++p) {
    want[p] = n * (cum[kf[p + 1]] - cum[kf[p]]) / cum.back();
    cnt[p] = std::max(1, int(std::floor(want[p])));
  }
  require(int(P) <= n, "too few surface cells (" + std::to_string(n) + ") for " + std::to_string(P) + " surface pieces");
  if (o.equal_halves) { // lower and upper surface: n/2 cells each (pieces TE–LE, LE–TE)
    require(P == 2 && n % 2 == 0, "equal_halves needs a sharp trailing edge and an even number of surface cells, got " +
                                      std::to_string(n) + " cells in " + std::to_string(P) + " pieces");
    want = {n / 2.0, n / 2.0};
    cnt = {n / 2, n / 2};
  }
  while (std::accumulate(cnt.begin(), cnt.end(), 0) < n) {
    std::size_t best = 0;
    for (std::size_t p = 1; p < P; ++p)
      if (want[p] - cnt[p] > want[best] - cnt[best]) best = p;
    ++cnt[best];
  }
  while (std::accumulate(cnt.begin(), cnt.end(), 0) > n) {
    std::size_t best = P;
    for (std::size_t p = 0; p < P; ++p)
      if (cnt[p] > 1 && (best == P || want[p] - cnt[p] < want[best] - cnt[best])) best = p;
    --cnt[best];
  }
  // Equidistribute within each piece.
  std::vector<double> out{0.0};
  for (std::size_t p = 0; p < P; ++p) {
    const double c0 = cum[kf[p]], c1 = cum[kf[p + 1]];
    std::size_t k = kf[p];
    for (int q = 1; q < cnt[p]; ++q) {
      const double target = c0 + (c1 - c0) * q / cnt[p];
      while (cum[k + 1] < target) ++k;
      const double w = (target - cum[k]) / (cum[k + 1] - cum[k]);
      out.push_back(s[k] + w * (s[k + 1] - s[k]));
    }
    out.push_back(forced[p + 1]);
  }
  return out;
}

std::array<double, 2> outer_point(double d, double te_x, double cx, double cy, double R) {
  const double l1 = te_x - cx;
  if (d <= l1) return {te_x - d, cy - R};
  if (d <= l1 + M_PI * R) {
    const double th = -0.5 * M_PI - (d - l1) / R;
    return {cx + R * std::cos(th), cy + R * std::sin(th)};
  }
  return {cx + (d - l1 - M_PI * R), cy + R};
}

} // namespace

std::vector<double> geometric_distribution(int n, double first, double length) {
  if (n < 1) throw std::runtime_error("geometric_distribution: n = " + std::to_string(n));
  if (!(first > 0 && first < length))
    throw std::runtime_error("geometric_distribution: first spacing " + num(first) + " not in (0, length = " +
                             num(length) + ")");
  // Sum_{k<n} r^k = length/first, solved for q = ln r by bisection.
  const double target = length / first;
  auto sum = [n](double q) { return std::abs(q) < 1e-12 ? double(n) : std::expm1(n * q) / std::expm1(q); };
  double lo = -50.0 / n, hi = 50.0 / n;
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (lo + hi);
    (sum(m) < target ? lo : hi) = m;
  }
  const double r = std::exp(0.5 * (lo + hi));
  std::vector<double> t(n + 1, 0.0);
  double h = first;
  for (int k = 1; k <= n; ++k, h *= r) t[k] = t[k - 1] + h;
  for (int k = 1; k < n; ++k) t[k] *= length / t[n];
  t[n] = length;
  return t;
}

Grid make_c_grid(const AirfoilGeometry &g, const CGridOptions &o) {
  require(o.ni_wake >= 1, "ni_wake " + std::to_string(o.ni_wake) + " < 1");
  const int ns = o.ni - 2 * o.ni_wake;
  require(ns >= 8, "ni " + std::to_string(o.ni) + " leaves " + std::to_string(ns) + " surface cells (need >= 8)");
  require(o.nj >= 4, "nj " + std::to_string(o.nj) + " < 4");
  require(o.farfield >= 2.0, "farfield " + num(o.farfield) + " < 2 chords");
  require(o.wall_spacing > 0 && o.wall_spacing * o.nj < o.farfield, "wall_spacing " + num(o.wall_spacing));
  require(o.le_spacing > 0, "le_spacing " + num(o.le_spacing));
  require(o.te_spacing > 0, "te_spacing " + num(o.te_spacing));
  require(o.wake_spacing_growth >= 0, "wake_spacing_growth " + num(o.wake_spacing_growth));
  require(o.outer_blend >= 0 && o.outer_blend <= 1, "outer_blend " + num(o.outer_blend) + " not in [0,1]");
  require(o.normal_blend > 0, "normal_blend " + num(o.normal_blend) + " <= 0");
  require(o.te_normal_blend >= 0, "te_normal_blend " + num(o.te_normal_blend) + " < 0");
  require(o.wake_control_length >= 0, "wake_control_length " + num(o.wake_control_length) + " < 0");
  require(o.smoothing_iterations >= 0, "smoothing_iterations " + std::to_string(o.smoothing_iterations));
  require(o.smoothing_tolerance >= 0, "smoothing_tolerance " + num(o.smoothing_tolerance));
  if (o.band_x0 >= 0) {
    require(o.band_x1 > o.band_x0, "band_x1 " + num(o.band_x1) + " <= band_x0 " + num(o.band_x0));
    require(o.band_spacing > 0, "band_spacing " + num(o.band_spacing));
  }
  require(g.size() >= 4 && g.spline_x.size() == g.breaks.size() - 1, "airfoil '" + g.name + "' has no spline");

  const int ni = o.ni, nj = o.nj, itl = c_grid_te_lower(o), itu = c_grid_te_upper(o);
  const double R = o.farfield, te_x = g.te_x, te_y = g.te_y;
  std::vector<double> xi(ni + 1), yi(ni + 1), S(ni + 1), xo(ni + 1), yo(ni + 1);

  // Surface nodes (TE points bit-identical to the closure point).
  const std::vector<double> sp = surface_distribution(g, ns, o);
  for (int k = 0; k <= ns; ++k) {
    const auto p = g.point(sp[k]);
    xi[itl + k] = p[0];
    yi[itl + k] = p[1];
    S[itl + k] = o.wall_spacing;
  }
  xi[itl] = xi[itu] = te_x;
  yi[itl] = yi[itu] = te_y;

  // Wake nodes, one array for both branches.
  auto seg = [&](int a, int b) { return std::hypot(xi[b] - xi[a], yi[b] - yi[a]); };
  const double h_te = 0.5 * (seg(itl, itl + 1) + seg(itu - 1, itu));
  const std::vector<double> wd = geometric_distribution(o.ni_wake, h_te, R);
  for (int k = 1; k <= o.ni_wake; ++k) {
    const double x = te_x + wd[k];
    xi[itl - k] = xi[itu + k] = x;
    yi[itl - k] = yi[itu + k] = te_y;
    S[itl - k] = S[itu + k] = o.wall_spacing * (1.0 + o.wake_spacing_growth * wd[k]);
    xo[itl - k] = xo[itu + k] = te_x + R * (o.outer_blend * wd[k] / R + (1 - o.outer_blend) * double(k) / o.ni_wake);
    yo[itl - k] = te_y - R;
    yo[itu + k] = te_y + R;
  }

  // Outer C nodes opposite the surface.
  const double x_le = g.point(g.s_le)[0], cx = 0.5 * (x_le + te_x), cy = te_y;
  const double Lo = 2 * (te_x - cx) + M_PI * R;
  for (int k = 0; k <= ns; ++k) {
    const double frac = o.outer_blend * sp[k] + (1 - o.outer_blend) * double(k) / ns;
    const auto p = outer_point(frac * Lo, te_x, cx, cy, R);
    xo[itl + k] = p[0];
    yo[itl + k] = p[1];
  }
  xo[itl] = xo[itu] = te_x;
  yo[itl] = te_y - R;
  yo[itu] = te_y + R;

  // Wanted j-line directions at j = 0: the normal (r_ξ turned +90°); on the
  // wake cut (0, ∓1). Sharp TE: each half of the field has a slightly concave
  // corner there, where surface normals converge onto the wake lines; the
  // directions turn from the surface normal to the wake normal over a blend
  // length along the surface. Blunt TE: the base midpoint is a 90° concave
  // corner; its direction is the bisector (1, ∓1)/√2, kept along the base,
  // and the directions turn from it to the wake normal along the wake and to
  // the surface normal along the surface. Blend lengths: at least
  // te_normal_blend and 0.75·θ·normal_blend where the directions converge (θ
  // the turn), so that the initial lines, which follow them for about
  // normal_blend, cannot cross.
  std::vector<double> wnx(ni + 1), wny(ni + 1);
  auto smooth = [](double d, double L) { const double w = L > 0 ? std::min(1.0, d / L) : 1.0; return w * w * (3 - 2 * w); };
  auto side_theta = [&](int i0, int i1, double wy) { // angle between surface normal and (0, wy)
    const double tx = xi[i1] - xi[i0], ty = yi[i1] - yi[i0];
    return std::acos(std::clamp(tx / std::hypot(tx, ty) * wy, -1.0, 1.0));
  };
  const double conv = 0.75 * o.normal_blend;
  const double blend_lo = g.sharp_te ? std::max(o.te_normal_blend, conv * side_theta(itl, itl + 1, -1.0)) : o.te_normal_blend;
  const double blend_up = g.sharp_te ? std::max(o.te_normal_blend, conv * side_theta(itu - 1, itu, 1.0)) : o.te_normal_blend;
  const double blend_wake = g.sharp_te ? 0.0 : std::max(o.te_normal_blend, conv * M_PI / 4);
  const double s_base_lo = g.sharp_te ? 0.0 : g.s[g.breaks[1]];
  const double s_base_up = g.sharp_te ? 1.0 : g.s[g.breaks[g.breaks.size() - 2]];
  for (int i = 0; i <= ni; ++i) {
    const int ip = std::min(i + 1, ni), im = std::max(i - 1, 0);
    const double tx = xi[ip] - xi[im], ty = yi[ip] - yi[im], tl = std::hypot(tx, ty);
    const bool lower = i <= itl || (i < itu && sp[i - itl] < g.s_le);
    const double wy = lower ? -1.0 : 1.0;
    // direction at the TE: the wake normal (sharp) or the base bisector (blunt)
    const double ex = g.sharp_te ? 0.0 : M_SQRT1_2, ey = g.sharp_te ? wy : wy * M_SQRT1_2;
    double nx = -ty / tl, ny = tx / tl, sw = 1.0;
    if (i < itl || i > itu) {
      nx = 0.0;
      ny = wy;
      sw = smooth(wd[i < itl ? itl - i : i - itu], blend_wake);
    } else {
      const double sv = sp[i - itl];
      const double d = (lower ? sv - s_base_lo : s_base_up - sv) * g.length;
      sw = d <= 0 ? 0.0 : smooth(d, lower ? blend_lo : blend_up);
    }
    nx = sw * nx + (1 - sw) * ex;
    ny = sw * ny + (1 - sw) * ey;
    const double l = std::hypot(nx, ny);
    wnx[i] = nx / l;
    wny[i] = ny / l;
  }
  // Algebraic initial grid: lines leaving j = 0 along the wanted directions n
  // and blending into the straight line to the outer node,
  // r = r_in + η(r_out − r_in) + h(η)(L n − (r_out − r_in)), h = η e^{−t/δ},
  // t = ηL the geometric distribution with first cell S_i, δ the blend length.
  Block b;
  b.name = "c-grid " + g.name;
  b.resize(ni, nj, 0);
  for (int i = 0; i <= ni; ++i) {
    const double dx = xo[i] - xi[i], dy = yo[i] - yi[i], len = std::hypot(dx, dy);
    const std::vector<double> t = geometric_distribution(nj, S[i], len);
    for (int j = 0; j <= nj; ++j) {
      const double f = t[j] / len, h = f * std::exp(-t[j] / o.normal_blend);
      b.x[b.node(i, j)] = j == 0 ? xi[i] : j == nj ? xo[i] : xi[i] + f * dx + h * (len * wnx[i] - dx);
      b.y[b.node(i, j)] = j == 0 ? yi[i] : j == nj ? yo[i] : yi[i] + f * dy + h * (len * wny[i] - dy);
    }
  }

  if (o.smoothing_iterations > 0) {
    EllipticOptions eo = o.elliptic;
    eo.max_iterations = o.smoothing_iterations;
    eo.tolerance = o.smoothing_tolerance;
    eo.wall_spacing = o.wall_spacing;
    eo.wall_spacing_per_node = S;
    eo.wall_control_weight.assign(ni + 1, 1.0);
    for (int k = 1; k <= o.ni_wake; ++k) { // wall control on the wake cut: 1 up to L, off beyond 2L
      const double q = o.wake_control_length > 0 ? std::clamp(wd[k] / o.wake_control_length - 1, 0.0, 1.0) : 1.0;
      eo.wall_control_weight[itl - k] = eo.wall_control_weight[itu + k] = 0.5 * (1 + std::cos(M_PI * q));
    }
    eo.wall_normal_x = wnx;
    eo.wall_normal_y = wny;
    b = elliptic_smooth(b, eo).block;
  }

  // Validity: every cell counter-clockwise with positive area.
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const std::size_t n0 = b.node(i, j), n1 = b.node(i + 1, j), n2 = b.node(i + 1, j + 1), n3 = b.node(i, j + 1);
      const double area = 0.5 * ((b.x[n2] - b.x[n0]) * (b.y[n3] - b.y[n1]) - (b.x[n3] - b.x[n1]) * (b.y[n2] - b.y[n0]));
      if (!(area > 0))
        throw std::runtime_error("make_c_grid: block 0 cell (" + std::to_string(i) + "," + std::to_string(j) +
                                 ") has area " + num(area) + " (airfoil '" + g.name + "')");
    }

  Grid grid;
  grid.dim = 2;
  grid.blocks.push_back(std::move(b));
  BoundaryPatch wall;
  wall.block = 0;
  wall.side = BlockSide::JMin;
  wall.lo = {itl, 0};
  wall.hi = {itu, 1}; // [lo, hi): one cell layer in the unused k direction, as hgrid.cpp
  wall.kind = BoundaryKind::Wall;
  grid.patches.push_back(wall);
  return grid;
}

} // namespace sdeu
