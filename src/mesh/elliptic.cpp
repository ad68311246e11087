// Elliptic (TTM) grid smoothing with Steger–Sorenson wall control, solved by
// alternating SLOR. Method and choices: see elliptic.hpp.
#include "mesh/elliptic.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace sdeu {

namespace {

std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// In-place Thomas algorithm for two right-hand sides sharing one matrix.
void thomas2(std::vector<double> &a, std::vector<double> &b, std::vector<double> &c, std::vector<double> &rx,
             std::vector<double> &ry, int n) {
  for (int k = 1; k < n; ++k) {
    const double w = a[k] / b[k - 1];
    b[k] -= w * c[k - 1];
    rx[k] -= w * rx[k - 1];
    ry[k] -= w * ry[k - 1];
  }
  rx[n - 1] /= b[n - 1];
  ry[n - 1] /= b[n - 1];
  for (int k = n - 2; k >= 0; --k) {
    rx[k] = (rx[k] - c[k] * rx[k + 1]) / b[k];
    ry[k] = (ry[k] - c[k] * ry[k + 1]) / b[k];
  }
}

struct Solver {
  int ni, nj, w; // w = ni + 1 (row stride)
  std::vector<double> &X, &Y;
  const EllipticOptions &o;
  std::vector<double> phi_w, psi_w; // wall corrections Δφ(i), Δψ(i) (decaying from j = 0)
  std::vector<double> phi_bg, psi_bg; // background controls from the initial grid, per node
  std::vector<double> ea, eb;       // e^{−a j}, e^{−b j}
  std::vector<double> S, tx, ty;    // wanted first-cell height; wall derivative target T
  std::vector<double> weight;       // wall-control weight per j = 0 node (empty: 1)
  std::vector<double> nx, ny;       // unit wall normals
  std::vector<double> a, b, c, rx, ry; // line workspace

  std::size_t id(int i, int j) const { return std::size_t(i) + std::size_t(w) * j; }

  // One-sided/central tangent along j = 0 and its normal (+90°).
  void wall_normals() {
    nx.assign(ni + 1, 0.0);
    ny.assign(ni + 1, 0.0);
    for (int i = 0; i <= ni; ++i) {
      const int ip = std::min(i + 1, ni), im = std::max(i - 1, 0);
      const double tx = X[id(ip, 0)] - X[id(im, 0)], ty = Y[id(ip, 0)] - Y[id(im, 0)];
      const double l = std::hypot(tx, ty);
      if (!(l > 0)) throw std::runtime_error("elliptic_smooth: coincident j = 0 nodes around i = " + std::to_string(i));
      nx[i] = -ty / l;
      ny[i] = tx / l;
    }
  }

  void update_wall_controls() {
    for (int i = 1; i < ni; ++i) {
      // Feedback of the actual first cell a = r(i,1) − r(i,0) onto the target
      // derivative: at a fixed point a = S n (height and direction).
      const double ax = X[id(i, 1)] - X[id(i, 0)], ay = Y[id(i, 1)] - Y[id(i, 0)];
      const double wt = weight.empty() ? 1.0 : weight[i];
      const double al = std::hypot(ax, ay), gain = (wt > 0 ? o.wall_feedback : 0.0) * std::hypot(tx[i], ty[i]) / al;
      double cx = gain * (S[i] * nx[i] - ax), cy = gain * (S[i] * ny[i] - ay);
      const double cl = std::hypot(cx, cy), cmax = 0.25 * std::hypot(tx[i], ty[i]);
      if (cl > cmax) { cx *= cmax / cl; cy *= cmax / cl; }
      // Anti-windup: keep T within a factor 2 of S and 45° of the normal.
      double txn = tx[i] + cx, tyn = ty[i] + cy;
      const double tn = txn * nx[i] + tyn * ny[i], tt = -txn * ny[i] + tyn * nx[i];
      const double tnc = std::clamp(tn, 0.5 * S[i], 2.0 * S[i]), ttc = std::clamp(tt, -tnc, tnc);
      tx[i] = tnc * nx[i] - ttc * ny[i];
      ty[i] = tnc * ny[i] + ttc * nx[i];
    }
    for (int i = 1; i < ni; ++i) {
      const double xe = tx[i], ye = ty[i];
      const double xx = 0.5 * (X[id(i + 1, 0)] - X[id(i - 1, 0)]), yx = 0.5 * (Y[id(i + 1, 0)] - Y[id(i - 1, 0)]);
      const double xxx = X[id(i + 1, 0)] - 2 * X[id(i, 0)] + X[id(i - 1, 0)];
      const double yxx = Y[id(i + 1, 0)] - 2 * Y[id(i, 0)] + Y[id(i - 1, 0)];
      const double xxe = 0.5 * (tx[i + 1] - tx[i - 1]), yxe = 0.5 * (ty[i + 1] - ty[i - 1]);
      const double xee = 0.5 * (-7 * X[id(i, 0)] + 8 * X[id(i, 1)] - X[id(i, 2)]) - 3 * xe;
      const double yee = 0.5 * (-7 * Y[id(i, 0)] + 8 * Y[id(i, 1)] - Y[id(i, 2)]) - 3 * ye;
      const double al = xe * xe + ye * ye, be = xx * xe + yx * ye, ga = xx * xx + yx * yx;
      const double J = xx * ye - xe * yx;
      const double Rx = -(al * xxx - 2 * be * xxe + ga * xee), Ry = -(al * yxx - 2 * be * yxe + ga * yee);
      // Wanted total controls at the wall, less the background there.
      double phi = (Rx * ye - Ry * xe) / (al * J) - phi_bg[id(i, 1)];
      double psi = (xx * Ry - yx * Rx) / (ga * J) - psi_bg[id(i, 1)];
      const double wt = weight.empty() ? 1.0 : weight[i], lim = 2 * o.control_limit;
      if (!std::isfinite(phi) || !std::isfinite(psi)) phi = psi = 0.0;
      phi = wt * std::clamp(phi, -lim, lim);
      psi = wt * std::clamp(psi, -lim, lim);
      phi_w[i] += o.control_relaxation * (phi - phi_w[i]);
      psi_w[i] += o.control_relaxation * (psi - psi_w[i]);
    }
  }

  // Coefficients at interior node (i,j): α, β·x_ξη terms, γ, φ, ψ.
  struct Local { double al, ga, phi, psi, bx, by; };
  Local local(int i, int j) const {
    const std::size_t p = id(i, j);
    const double xx = 0.5 * (X[p + 1] - X[p - 1]), yx = 0.5 * (Y[p + 1] - Y[p - 1]);
    const double xe = 0.5 * (X[p + w] - X[p - w]), ye = 0.5 * (Y[p + w] - Y[p - w]);
    const double be = xx * xe + yx * ye;
    const double xxe = 0.25 * (X[p + w + 1] - X[p - w + 1] - X[p + w - 1] + X[p - w - 1]);
    const double yxe = 0.25 * (Y[p + w + 1] - Y[p - w + 1] - Y[p + w - 1] + Y[p - w - 1]);
    const double phi = std::clamp(phi_bg[p] + phi_w[i] * ea[j], -o.control_limit, o.control_limit);
    const double psi = std::clamp(psi_bg[p] + psi_w[i] * eb[j], -o.control_limit, o.control_limit);
    return {xe * xe + ye * ye, xx * xx + yx * yx, phi, psi, 2 * be * xxe, 2 * be * yxe};
  }

  double relax(int i, int j, double xs, double ys) {
    const std::size_t p = id(i, j);
    const double dx = o.relaxation * (xs - X[p]), dy = o.relaxation * (ys - Y[p]);
    const double d = std::min(std::hypot(X[p + w] - X[p], Y[p + w] - Y[p]), std::hypot(X[p] - X[p - w], Y[p] - Y[p - w]));
    X[p] += dx;
    Y[p] += dy;
    const double c = std::hypot(dx, dy) / d;
    return std::isfinite(c) ? c : HUGE_VAL;
  }

  double sweep_j_lines() {
    double change = 0.0;
    const int n = nj - 1;
    for (int i = 1; i < ni; ++i) {
      for (int q = 0; q < n; ++q) {
        const int j = q + 1;
        const Local L = local(i, j);
        const std::size_t p = id(i, j);
        a[q] = L.ga * (1 - 0.5 * L.psi);
        b[q] = -2 * (L.al + L.ga);
        c[q] = L.ga * (1 + 0.5 * L.psi);
        rx[q] = -L.al * (X[p + 1] + X[p - 1]) - 0.5 * L.al * L.phi * (X[p + 1] - X[p - 1]) + L.bx;
        ry[q] = -L.al * (Y[p + 1] + Y[p - 1]) - 0.5 * L.al * L.phi * (Y[p + 1] - Y[p - 1]) + L.by;
      }
      rx[0] -= a[0] * X[id(i, 0)];
      ry[0] -= a[0] * Y[id(i, 0)];
      rx[n - 1] -= c[n - 1] * X[id(i, nj)];
      ry[n - 1] -= c[n - 1] * Y[id(i, nj)];
      thomas2(a, b, c, rx, ry, n);
      for (int q = 0; q < n; ++q) change = std::max(change, relax(i, q + 1, rx[q], ry[q]));
    }
    return change;
  }

  double sweep_i_lines() {
    double change = 0.0;
    const int n = ni - 1;
    for (int j = 1; j < nj; ++j) {
      for (int q = 0; q < n; ++q) {
        const int i = q + 1;
        const Local L = local(i, j);
        const std::size_t p = id(i, j);
        a[q] = L.al * (1 - 0.5 * L.phi);
        b[q] = -2 * (L.al + L.ga);
        c[q] = L.al * (1 + 0.5 * L.phi);
        rx[q] = -L.ga * (X[p + w] + X[p - w]) - 0.5 * L.ga * L.psi * (X[p + w] - X[p - w]) + L.bx;
        ry[q] = -L.ga * (Y[p + w] + Y[p - w]) - 0.5 * L.ga * L.psi * (Y[p + w] - Y[p - w]) + L.by;
      }
      rx[0] -= a[0] * X[id(0, j)];
      ry[0] -= a[0] * Y[id(0, j)];
      rx[n - 1] -= c[n - 1] * X[id(ni, j)];
      ry[n - 1] -= c[n - 1] * Y[id(ni, j)];
      thomas2(a, b, c, rx, ry, n);
      for (int q = 0; q < n; ++q) change = std::max(change, relax(q + 1, j, rx[q], ry[q]));
    }
    return change;
  }
};

} // namespace

EllipticResult elliptic_smooth(const Block &initial, const EllipticOptions &o) {
  if (initial.nk != 0) throw std::runtime_error("elliptic_smooth: block '" + initial.name + "' is 3D (nk = " +
                                                std::to_string(initial.nk) + ")");
  if (initial.ni < 3 || initial.nj < 3)
    throw std::runtime_error("elliptic_smooth: block '" + initial.name + "' too small: " + std::to_string(initial.ni) +
                             " x " + std::to_string(initial.nj) + " cells (need >= 3 x 3)");
  if (initial.x.size() != initial.node_count() || initial.y.size() != initial.node_count())
    throw std::runtime_error("elliptic_smooth: block '" + initial.name + "' has " + std::to_string(initial.x.size()) +
                             " coordinates for " + std::to_string(initial.node_count()) + " nodes");
  if (o.max_iterations < 0) throw std::runtime_error("elliptic_smooth: max_iterations " + std::to_string(o.max_iterations));
  if (!(o.relaxation > 0 && o.relaxation < 2)) throw std::runtime_error("elliptic_smooth: relaxation " + num(o.relaxation) + " not in (0,2)");
  if (!(o.control_relaxation >= 0 && o.control_relaxation <= 1))
    throw std::runtime_error("elliptic_smooth: control_relaxation " + num(o.control_relaxation) + " not in [0,1]");
  if (!(o.control_limit >= 0 && o.control_limit <= 2))
    throw std::runtime_error("elliptic_smooth: control_limit " + num(o.control_limit) + " not in [0,2]");
  if (!(o.decay_a >= 0) || !(o.decay_b >= 0))
    throw std::runtime_error("elliptic_smooth: decay factors " + num(o.decay_a) + ", " + num(o.decay_b) + " must be >= 0");
  if (!(o.wall_feedback >= 0 && o.wall_feedback <= 1))
    throw std::runtime_error("elliptic_smooth: wall_feedback " + num(o.wall_feedback) + " not in [0,1]");

  EllipticResult res;
  res.block = initial;
  Block &B = res.block;
  const int ni = B.ni, nj = B.nj;
  Solver s{ni, nj, ni + 1, B.x, B.y, o, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};
  s.phi_w.assign(ni + 1, 0.0);
  s.psi_w.assign(ni + 1, 0.0);
  s.phi_bg.assign(B.node_count(), 0.0);
  s.psi_bg.assign(B.node_count(), 0.0);
  if (o.background_control) {
    // Inverse of the TTM equations on the initial grid: the φ, ψ for which it
    // is an exact discrete solution (2x2 system per node, as at the wall).
    for (int j = 1; j < nj; ++j)
      for (int i = 1; i < ni; ++i) {
        const std::size_t p = s.id(i, j), w = std::size_t(ni + 1);
        const double *X = B.x.data(), *Y = B.y.data();
        const double xx = 0.5 * (X[p + 1] - X[p - 1]), yx = 0.5 * (Y[p + 1] - Y[p - 1]);
        const double xe = 0.5 * (X[p + w] - X[p - w]), ye = 0.5 * (Y[p + w] - Y[p - w]);
        const double xxx = X[p + 1] - 2 * X[p] + X[p - 1], yxx = Y[p + 1] - 2 * Y[p] + Y[p - 1];
        const double xee = X[p + w] - 2 * X[p] + X[p - w], yee = Y[p + w] - 2 * Y[p] + Y[p - w];
        const double xxe = 0.25 * (X[p + w + 1] - X[p - w + 1] - X[p + w - 1] + X[p - w - 1]);
        const double yxe = 0.25 * (Y[p + w + 1] - Y[p - w + 1] - Y[p + w - 1] + Y[p - w - 1]);
        const double al = xe * xe + ye * ye, be = xx * xe + yx * ye, ga = xx * xx + yx * yx, J = xx * ye - xe * yx;
        if (!(J > 0))
          throw std::runtime_error("elliptic_smooth: block '" + B.name + "' initial grid has Jacobian " + num(J) +
                                   " at node (" + std::to_string(i) + "," + std::to_string(j) + ")");
        const double Rx = -(al * xxx - 2 * be * xxe + ga * xee), Ry = -(al * yxx - 2 * be * yxe + ga * yee);
        auto dist = [&](std::size_t q) { return std::hypot(X[q] - X[p], Y[q] - Y[p]); };
        const double dip = dist(p + 1), dim = dist(p - 1), djp = dist(p + w), djm = dist(p - w);
        const double phi1 = -2 * (dip - dim) / (dip + dim), psi1 = -2 * (djp - djm) / (djp + djm);
        const double m = o.background_limit;
        s.phi_bg[p] = std::clamp((Rx * ye - Ry * xe) / (al * J), phi1 - m, phi1 + m);
        s.psi_bg[p] = std::clamp((xx * Ry - yx * Rx) / (ga * J), psi1 - m, psi1 + m);
      }
    for (int pass = 0; pass < o.background_smoothing; ++pass) { // (1,2,1)/4 filter in i and j
      for (auto *f : {&s.phi_bg, &s.psi_bg}) {
        std::vector<double> g = *f;
        for (int j = 1; j < nj; ++j)
          for (int i = 1; i < ni; ++i) {
            const std::size_t p = s.id(i, j), w = std::size_t(ni + 1);
            const double gi = (i > 1 && i < ni - 1) ? 0.25 * ((*f)[p - 1] + 2 * (*f)[p] + (*f)[p + 1]) : (*f)[p];
            g[p] = gi;
            (void)w;
          }
        *f = g;
        for (int j = 1; j < nj; ++j)
          for (int i = 1; i < ni; ++i) {
            const std::size_t p = s.id(i, j), w = std::size_t(ni + 1);
            (*f)[p] = (j > 1 && j < nj - 1) ? 0.25 * (g[p - w] + 2 * g[p] + g[p + w]) : g[p];
          }
      }
    }
  }
  s.ea.resize(nj + 1);
  s.eb.resize(nj + 1);
  for (int j = 0; j <= nj; ++j) {
    s.ea[j] = std::exp(-o.decay_a * j);
    s.eb[j] = std::exp(-o.decay_b * j);
  }
  const int nmax = std::max(ni, nj);
  for (auto *v : {&s.a, &s.b, &s.c, &s.rx, &s.ry}) v->assign(nmax, 0.0);
  if (o.orthogonality_control) {
    if (!o.wall_spacing_per_node.empty() && int(o.wall_spacing_per_node.size()) != ni + 1)
      throw std::runtime_error("elliptic_smooth: wall_spacing_per_node has " +
                               std::to_string(o.wall_spacing_per_node.size()) + " values, block has " +
                               std::to_string(ni + 1) + " nodes along i");
    s.S = o.wall_spacing_per_node.empty() ? std::vector<double>(ni + 1, o.wall_spacing) : o.wall_spacing_per_node;
    s.wall_normals();
    if (!o.wall_control_weight.empty()) {
      if (int(o.wall_control_weight.size()) != ni + 1)
        throw std::runtime_error("elliptic_smooth: wall_control_weight has " + std::to_string(o.wall_control_weight.size()) +
                                 " values, block has " + std::to_string(ni + 1) + " nodes along i");
      for (int i = 0; i <= ni; ++i)
        if (!(o.wall_control_weight[i] >= 0 && o.wall_control_weight[i] <= 1))
          throw std::runtime_error("elliptic_smooth: wall_control_weight " + num(o.wall_control_weight[i]) + " at i = " +
                                   std::to_string(i) + " not in [0,1]");
      s.weight = o.wall_control_weight;
    }
    if (!o.wall_normal_x.empty() || !o.wall_normal_y.empty()) {
      if (int(o.wall_normal_x.size()) != ni + 1 || int(o.wall_normal_y.size()) != ni + 1)
        throw std::runtime_error("elliptic_smooth: wall_normal_x/y have " + std::to_string(o.wall_normal_x.size()) +
                                 "/" + std::to_string(o.wall_normal_y.size()) + " values, block has " +
                                 std::to_string(ni + 1) + " nodes along i");
      for (int i = 0; i <= ni; ++i) {
        const double l = std::hypot(o.wall_normal_x[i], o.wall_normal_y[i]);
        if (!(l > 0) || s.nx[i] * o.wall_normal_x[i] + s.ny[i] * o.wall_normal_y[i] <= 0)
          throw std::runtime_error("elliptic_smooth: wall normal at i = " + std::to_string(i) + " (" +
                                   num(o.wall_normal_x[i]) + ", " + num(o.wall_normal_y[i]) +
                                   ") is zero or points into the wall");
        s.nx[i] = o.wall_normal_x[i] / l;
        s.ny[i] = o.wall_normal_y[i] / l;
      }
    }
    s.tx.resize(ni + 1);
    s.ty.resize(ni + 1);
    for (int i = 0; i <= ni; ++i) {
      if (!(s.S[i] > 0)) throw std::runtime_error("elliptic_smooth: wall spacing " + num(s.S[i]) + " at i = " + std::to_string(i));
      const double d1 = std::hypot(B.x[s.id(i, 1)] - B.x[s.id(i, 0)], B.y[s.id(i, 1)] - B.y[s.id(i, 0)]);
      const double d2 = std::hypot(B.x[s.id(i, 2)] - B.x[s.id(i, 1)], B.y[s.id(i, 2)] - B.y[s.id(i, 1)]);
      const double r = std::clamp(d2 / d1, 0.5, 2.0);
      const double m = s.S[i] * (11 - 7 * r + 2 * r * r) / 6;
      s.tx[i] = m * s.nx[i];
      s.ty[i] = m * s.ny[i];
    }
  }
  double change = 0.0;
  int it = 0;
  while (it < o.max_iterations) {
    if (o.orthogonality_control) s.update_wall_controls();
    change = std::max(s.sweep_j_lines(), s.sweep_i_lines());
    ++it;
    if (!std::isfinite(change))
      throw std::runtime_error("elliptic_smooth: block '" + B.name + "' diverged at iteration " + std::to_string(it));
    if (change < o.tolerance) break;
  }
  res.iterations = it;
  res.final_change = change;
  return res;
}

} // namespace sdeu
