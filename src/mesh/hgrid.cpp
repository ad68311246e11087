// Two-block algebraic H-grid around the parabolic-arc airfoil (see hgrid.hpp
// for the layout and the choice of the domain). Point distributions are the
// tanh/tan stretching functions of Vinokur, "On one-dimensional stretching
// functions for finite-difference calculations", J. Comput. Phys. 50 (1983)
// 215-234: smooth (no jump in the stretching ratio) and set by end spacings.
#include "mesh/hgrid.hpp"

#include "mesh/grid_quality.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace sdeu {

namespace {

[[noreturn]] void bad_option(const char *name, double value, const char *why) {
  std::ostringstream os;
  os.precision(17);
  os << "make_parabolic_h_grid: option " << name << " = " << value << " " << why;
  throw std::runtime_error(os.str());
}

// g > 0 with sinh(g)/g = B (B > 1) or sin(g)/g = B (0 < B < 1, g < pi).
double vinokur_parameter(double B) {
  double lo = 0.0, hi;
  if (B > 1.0) {
    hi = 1.0;
    while (std::sinh(hi) / hi < B) hi *= 2.0;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (std::sinh(mid) / mid < B ? lo : hi) = mid;
    }
  } else {
    hi = 3.14159265358979323846; // pi
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (std::sin(mid) / mid > B ? lo : hi) = mid;
    }
  }
  return 0.5 * (lo + hi);
}

bool near_uniform(double B) { return std::fabs(B - 1.0) < 1e-9; }

// n+1 points on [0,1], first interval ~ds0 (relative to the length), stretched
// towards 1.
std::vector<double> one_sided(int n, double ds0) {
  std::vector<double> s(n + 1);
  const double B = 1.0 / (n * ds0);
  const bool hyp = B > 1.0;
  const double d = near_uniform(B) ? 0.0 : 0.5 * vinokur_parameter(B);
  for (int m = 0; m <= n; ++m) {
    const double xi = double(m) / n;
    if (d == 0.0) s[m] = xi;
    else if (hyp) s[m] = 1.0 + std::tanh(d * (xi - 1.0)) / std::tanh(d);
    else s[m] = 1.0 + std::tan(d * (xi - 1.0)) / std::tan(d);
  }
  s[0] = 0.0;
  s[n] = 1.0;
  return s;
}

// n+1 points on [0,1] with first interval ~ds0 and last ~ds1 (relative).
std::vector<double> two_sided(int n, double ds0, double ds1) {
  std::vector<double> s(n + 1);
  const double A = std::sqrt(ds1 / ds0);
  const double B = 1.0 / (n * std::sqrt(ds0 * ds1));
  const bool hyp = B > 1.0;
  const double g = near_uniform(B) ? 0.0 : vinokur_parameter(B);
  for (int m = 0; m <= n; ++m) {
    const double xi = double(m) / n;
    double u;
    if (g == 0.0) u = xi;
    else if (hyp) u = 0.5 * (1.0 + std::tanh(g * (xi - 0.5)) / std::tanh(0.5 * g));
    else u = 0.5 * (1.0 + std::tan(g * (xi - 0.5)) / std::tan(0.5 * g));
    s[m] = u / (A + (1.0 - A) * u);
  }
  s[0] = 0.0;
  s[n] = 1.0;
  return s;
}

void validate(const HGridOptions &o) {
  auto finite = [](const char *name, double v) {
    if (!std::isfinite(v)) bad_option(name, v, "is not finite");
  };
  finite("thickness", o.thickness);
  finite("x_upstream", o.x_upstream);
  finite("x_downstream", o.x_downstream);
  finite("height", o.height);
  finite("le_spacing", o.le_spacing);
  finite("te_spacing", o.te_spacing);
  finite("wall_spacing", o.wall_spacing);
  finite("orthogonal_blend", o.orthogonal_blend);
  if (!(o.thickness > 0.0))
    bad_option("thickness", o.thickness, "must be > 0 (tau = 0 would make the two surfaces coincide)");
  if (o.x_upstream >= 0.0) bad_option("x_upstream", o.x_upstream, "must be < 0 (upstream of the LE)");
  if (o.x_downstream <= 1.0) bad_option("x_downstream", o.x_downstream, "must be > 1 (downstream of the TE)");
  if (!(o.height > 0.5 * o.thickness))
    bad_option("height", o.height, "must exceed the half thickness tau/2 of the airfoil");
  if (o.ni_airfoil < 1) bad_option("ni_airfoil", o.ni_airfoil, "must be >= 1");
  if (o.ni - o.ni_airfoil < 2)
    bad_option("ni", o.ni, "must leave >= 2 cells off the airfoil (ni - ni_airfoil >= 2)");
  if (o.ni_upstream != -1 && (o.ni_upstream < 1 || o.ni_upstream > o.ni - o.ni_airfoil - 1))
    bad_option("ni_upstream", o.ni_upstream, "must be -1 (automatic) or in [1, ni - ni_airfoil - 1]");
  if (o.nj < 1) bad_option("nj", o.nj, "must be >= 1");
  if (!(o.le_spacing > 0.0 && o.le_spacing < 0.5))
    bad_option("le_spacing", o.le_spacing, "must be in (0, 0.5) chords");
  if (!(o.te_spacing > 0.0 && o.te_spacing < 0.5))
    bad_option("te_spacing", o.te_spacing, "must be in (0, 0.5) chords");
  if (!(o.le_spacing < -o.x_upstream))
    bad_option("le_spacing", o.le_spacing, "must be smaller than the upstream length -x_upstream");
  if (!(o.te_spacing < o.x_downstream - 1.0))
    bad_option("te_spacing", o.te_spacing, "must be smaller than the downstream length x_downstream - 1");
  if (!(o.wall_spacing > 0.0 && o.wall_spacing < o.height - 0.5 * o.thickness))
    bad_option("wall_spacing", o.wall_spacing, "must be in (0, height - tau/2)");
  if (o.orthogonal_blend < 0.0) bad_option("orthogonal_blend", o.orthogonal_blend, "must be >= 0");
}

} // namespace

int h_grid_upstream_cells(const HGridOptions &o) {
  if (o.ni_upstream != -1) return o.ni_upstream;
  const int off = o.ni - o.ni_airfoil;
  const double lu = -o.x_upstream, ld = o.x_downstream - 1.0;
  int n = int(std::lround(off * lu / (lu + ld)));
  if (n < 1) n = 1;
  if (n > off - 1) n = off - 1;
  return n;
}

Grid make_parabolic_h_grid(const HGridOptions &o) {
  validate(o);
  const int ni = o.ni, nj = o.nj, naf = o.ni_airfoil;
  const int nup = h_grid_upstream_cells(o), ndn = ni - naf - nup;
  const int ile = nup, ite = nup + naf; // node indices of LE and TE (block 0)
  const double tau = o.thickness, H = o.height;
  const double lu = -o.x_upstream, ld = o.x_downstream - 1.0;

  // Node x positions along block 0 (shared by every j line before the shear).
  std::vector<double> xs(ni + 1);
  {
    const auto up = one_sided(nup, o.le_spacing / lu);
    for (int i = 0; i <= nup; ++i) xs[i] = o.x_upstream + lu * (1.0 - up[nup - i]);
    const auto af = two_sided(naf, o.le_spacing, o.te_spacing);
    for (int m = 0; m <= naf; ++m) xs[ile + m] = af[m];
    const auto dn = one_sided(ndn, o.te_spacing / ld);
    for (int m = 0; m <= ndn; ++m) xs[ite + m] = 1.0 + ld * dn[m];
    xs[0] = o.x_upstream;
    xs[ile] = 0.0;
    xs[ite] = 1.0;
    xs[ni] = o.x_downstream;
  }
  // Surface height and slope at each i; at the sharp LE/TE the mean slope.
  std::vector<double> ys(ni + 1, 0.0), slope(ni + 1, 0.0);
  for (int i = ile; i <= ite; ++i) {
    const double x = xs[i];
    ys[i] = 2.0 * tau * x * (1.0 - x);
    slope[i] = 2.0 * tau * (1.0 - 2.0 * x);
  }
  ys[ile] = ys[ite] = 0.0;
  slope[ile] = tau;
  slope[ite] = -tau;

  const auto eta = one_sided(nj, o.wall_spacing / H);

  Grid g;
  g.dim = 2;
  g.blocks.resize(2);
  Block &up = g.blocks[0];
  up.name = "upper";
  up.resize(ni, nj, 0);
  for (int j = 0; j <= nj; ++j)
    for (int i = 0; i <= ni; ++i) {
      const std::size_t n = up.node(i, j);
      if (j == 0) {
        up.x[n] = xs[i];
        up.y[n] = ys[i];
      } else if (j == nj) {
        up.x[n] = xs[i];
        up.y[n] = H;
      } else {
        const double d = (H - ys[i]) * eta[j];
        const double w = o.orthogonal_blend > 0.0
                             ? std::exp(-d / o.orthogonal_blend) * (1.0 - eta[j])
                             : 0.0;
        up.x[n] = xs[i] - slope[i] * d * w;
        up.y[n] = ys[i] + d;
      }
    }

  // Lower block: mirror y -> -y with i reversed (keeps the cells
  // counter-clockwise); y = 0 stays +0.0 so interface nodes are bit-identical.
  Block &lo = g.blocks[1];
  lo.name = "lower";
  lo.resize(ni, nj, 0);
  for (int j = 0; j <= nj; ++j)
    for (int i = 0; i <= ni; ++i) {
      const std::size_t s = up.node(ni - i, j), n = lo.node(i, j);
      lo.x[n] = up.x[s];
      lo.y[n] = up.y[s] == 0.0 ? 0.0 : -up.y[s];
    }

  BoundaryPatch wall;
  wall.side = BlockSide::JMin;
  wall.kind = BoundaryKind::Wall;
  wall.block = 0;
  wall.lo = {ile, 0};
  wall.hi = {ite, 1};
  g.patches.push_back(wall);
  wall.block = 1;
  wall.lo = {ndn, 0};
  wall.hi = {ndn + naf, 1};
  g.patches.push_back(wall);

  check_grid(g);
  return g;
}

} // namespace sdeu
