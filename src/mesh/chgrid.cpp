// C-H wing grid: 2D elliptic C-slices of the lofted sections, a
// zero-thickness tip sheet, geometric stations to the spanwise far field.
// Method, topology and choices: see chgrid.hpp.
#include "mesh/chgrid.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "mesh/number_text.hpp"

namespace sdeu {

namespace {

void require(bool ok, const std::string &what) {
  if (!ok) throw std::runtime_error("make_ch_grid: " + what);
}

// ∫ dt/h of the two-sided size field over [0, t] (g > 0), and its inverse.
struct TwoSided {
  double h0, h1, L, g, ts; // ts: where the two branches of h meet
  double F(double t) const {
    if (t <= ts) return std::log1p(g * t / h0) / g;
    return F(ts) + (std::log(h1 + g * (L - ts)) - std::log(h1 + g * (L - t))) / g;
  }
  double inverse(double f) const {
    if (f <= F(ts)) return h0 * std::expm1(g * f) / g;
    return L - h1 * std::expm1(g * (F(L) - f)) / g;
  }
};

TwoSided two_sided(double h0, double h1, double L, double g) {
  return {h0, h1, L, g, std::clamp((h1 - h0 + g * L) / (2 * g), 0.0, L)};
}

// The C-slice of the tip section made a zero-thickness sheet (chgrid.hpp).
void make_sheet(Block &b, int ni_wake, double decay) {
  const int ni = b.ni, nj = b.nj, ile = ni / 2;
  std::vector<double> dx(ni + 1, 0.0), dz(ni + 1, 0.0);
  for (int i = ni_wake; i <= ile; ++i) {
    const int p = ni - i;
    const std::size_t a = b.node(i, 0), c = b.node(p, 0);
    const double mx = i == ile ? b.x[a] : 0.5 * (b.x[a] + b.x[c]);
    const double mz = i == ile ? b.y[a] : 0.5 * (b.y[a] + b.y[c]);
    dx[i] = mx - b.x[a];
    dz[i] = mz - b.y[a];
    dx[p] = mx - b.x[c];
    dz[p] = mz - b.y[c];
  }
  for (int i = 0; i <= ni; ++i) {
    if (dx[i] == 0.0 && dz[i] == 0.0) continue;
    double t = 0.0;
    double px = b.x[b.node(i, 0)], pz = b.y[b.node(i, 0)];
    for (int j = 1; j < nj; ++j) {
      const std::size_t n = b.node(i, j);
      t += std::hypot(b.x[n] - px, b.y[n] - pz);
      px = b.x[n];
      pz = b.y[n];
      const double w = std::exp(-t / decay);
      b.x[n] += w * dx[i];
      b.y[n] += w * dz[i];
    }
  }
  // the sheet itself: one value written to both nodes of each pair
  for (int i = ni_wake; i <= ile; ++i) {
    const std::size_t a = b.node(i, 0), c = b.node(ni - i, 0);
    b.x[a] += dx[i];
    b.y[a] += dz[i];
    b.x[c] = b.x[a];
    b.y[c] = b.y[a];
  }
  // Leading-edge fold: node (ile, m) on the extension of the sheet chord from
  // node ile − m to the leading edge, for m = 1, 2, 4, 8: flat corners on
  // this grid and on the coarser ones of grid sequencing (every other node
  // line), whose leading-edge cells are made of exactly these nodes.
  const std::size_t A = b.node(ile, 0);
  for (int m = 1; m <= std::min(8, nj / 4) && ile - m >= ni_wake; m *= 2) {
    const std::size_t B = b.node(ile - m, 0), D = b.node(ile, m);
    const double ux = b.x[A] - b.x[B], uz = b.y[A] - b.y[B], ul = std::hypot(ux, uz);
    const double len = std::hypot(b.x[D] - b.x[A], b.y[D] - b.y[A]);
    b.x[D] = b.x[A] + len * ux / ul;
    b.y[D] = b.y[A] + len * uz / ul;
  }
}

} // namespace

std::vector<double> two_sided_distribution(int n, double h0, double h1, double L) {
  if (n < 1) throw std::runtime_error("two_sided_distribution: n = " + std::to_string(n));
  if (!(h0 > 0 && h1 > 0 && h0 < L && h1 < L))
    throw std::runtime_error("two_sided_distribution: end spacings " + number_text(h0) + ", " + number_text(h1) +
                             " not in (0, length = " + number_text(L) + ")");
  std::vector<double> t(n + 1);
  if (n * std::min(h0, h1) >= L) { // the ends ask for fewer cells than n: uniform, finer than asked
    for (int q = 0; q <= n; ++q) t[q] = L * q / n;
    return t;
  }
  double lo = 1e-12 / L, hi = 1e6 / L; // N(g) = F(L) decreases in g
  for (int it = 0; it < 200; ++it) {
    const double m = std::sqrt(lo * hi);
    (two_sided(h0, h1, L, m).F(L) > n ? lo : hi) = m;
  }
  const TwoSided d = two_sided(h0, h1, L, std::sqrt(lo * hi));
  const double FL = d.F(L);
  for (int q = 1; q < n; ++q) t[q] = d.inverse(FL * q / n);
  t[0] = 0.0;
  t[n] = L;
  return t;
}

Grid make_ch_grid(const Wing &wing, const CHGridOptions &o) {
  const CGridOptions &so = o.slice;
  const int ni = so.ni, nj = so.nj, ns = so.ni - 2 * so.ni_wake;
  require(so.ni_wake >= 1 && ns >= 8 && ns % 2 == 0,
          "-grid_ni " + std::to_string(ni) + " with -grid_ni_wake " + std::to_string(so.ni_wake) + " leaves " +
              std::to_string(ns) + " surface cells (need an even number >= 8)");
  require(o.nk_wing >= 2, "-grid_nk_wing " + std::to_string(o.nk_wing) + " < 2 (the tip cap and one more layer)");
  require(o.nk > o.nk_wing, "-grid_nk " + std::to_string(o.nk) + " must exceed -grid_nk_wing " + std::to_string(o.nk_wing));
  // Each slice's outer C lies farfield from its own mid-chord; with sweep the
  // upstream boundary of an outboard slice comes closer to the root by the
  // shift of the mid-chord line, and a surface point is up to half a chord
  // from its mid-chord: a lower bound of the far field's distance from the wing.
  double mid_lo = 1e300, mid_hi = -1e300, half_chord = 0.0;
  for (const WingStation &st : wing.stations) {
    mid_lo = std::min(mid_lo, st.x_le + 0.5 * st.chord);
    mid_hi = std::max(mid_hi, st.x_le + 0.5 * st.chord);
    half_chord = std::max(half_chord, 0.5 * st.chord);
  }
  const double clearance = o.farfield - (mid_hi - mid_lo + half_chord) / wing.root_chord();
  require(clearance >= 10.0, "-grid_farfield " + number_text(o.farfield) + " puts the far field as close as " +
                                 number_text(clearance) + " root chords to the wing (swept mid-chord line); need >= 10");
  require(o.sheet_decay > 0, "sheet_decay " + number_text(o.sheet_decay) + " <= 0");
  const double c_root = wing.root_chord(), span = wing.semispan() / c_root;
  const double y_far = o.span_farfield < 0 ? span + o.farfield : o.span_farfield;
  require(y_far >= span + 10.0, "-grid_span_farfield " + number_text(y_far) + " is closer than 10 root chords to the tip at y = " +
                                    number_text(span));
  require(o.root_spacing > 0 && o.root_spacing < 1, "-grid_root_spacing " + number_text(o.root_spacing) + " not in (0,1)");
  require(o.tip_spacing > 0 && o.tip_spacing < 1, "-grid_tip_spacing " + number_text(o.tip_spacing) + " not in (0,1)");

  // spanwise stations (root chords)
  std::vector<double> y = two_sided_distribution(o.nk_wing, o.root_spacing, o.tip_spacing, 1.0);
  for (double &v : y) v *= span;
  y.back() = span;
  const std::vector<double> beyond = geometric_distribution(o.nk - o.nk_wing, span - y[o.nk_wing - 1], y_far - span);
  for (int k = 1; k <= o.nk - o.nk_wing; ++k) y.push_back(span + beyond[k]);
  y.back() = y_far;

  Block b;
  b.name = "c-h grid " + wing.file.substr(wing.file.find_last_of('/') + 1);
  b.resize(ni, nj, o.nk);
  auto place = [&](const Block &slice, const WingSection &ws, int k) {
    const double sc = ws.chord / c_root, x0 = ws.x_le / c_root, z0 = ws.z_le / c_root;
    for (int j = 0; j <= nj; ++j)
      for (int i = 0; i <= ni; ++i) {
        const std::size_t from = slice.node(ni - i, j), to = b.node(i, j, k);
        b.x[to] = x0 + sc * slice.x[from];
        b.y[to] = y[k];
        b.z[to] = z0 + sc * slice.y[from];
      }
  };
  auto slice_at = [&](const WingSection &ws, int k) {
    CGridOptions c = so;
    c.farfield = o.farfield / (ws.chord / c_root);
    c.equal_halves = true;
    try {
      return make_c_grid(ws.shape, c).blocks[0];
    } catch (const std::exception &e) {
      throw std::runtime_error("make_ch_grid: C-slice k = " + std::to_string(k) + " (y = " + number_text(y[k]) +
                               " root chords): " + e.what());
    }
  };
  for (int k = 0; k < o.nk_wing; ++k) {
    const WingSection ws = wing_section_at(wing, y[k] * c_root);
    place(slice_at(ws, k), ws, k);
  }
  const WingSection tip = wing_section_at(wing, wing.semispan());
  Block sheet = slice_at(tip, o.nk_wing);
  make_sheet(sheet, so.ni_wake, o.sheet_decay);
  for (int k = o.nk_wing; k <= o.nk; ++k) place(sheet, tip, k);

  Grid g;
  g.dim = 3;
  g.blocks.push_back(std::move(b));
  g.patches.push_back({0, BlockSide::JMin, {so.ni_wake, 0}, {ni - so.ni_wake, o.nk_wing}, BoundaryKind::Wall});
  g.patches.push_back({0, BlockSide::KMin, {0, 0}, {ni, nj}, BoundaryKind::Symmetry});
  return g;
}

} // namespace sdeu
