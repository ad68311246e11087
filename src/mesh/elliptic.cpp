// Elliptic (TTM) grid smoothing with background controls from the initial
// grid and Steger–Sorenson wall control, solved by alternating SLOR. Method
// and choices: see elliptic.hpp.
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

void check_size(const std::vector<double> &v, int n, const char *what) {
  if (!v.empty() && int(v.size()) != n)
    throw std::runtime_error(std::string("elliptic_smooth: ") + what + " has " + std::to_string(v.size()) +
                             " values, the block has " + std::to_string(n) + " nodes along i");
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

class Solver {
public:
  Solver(Block &B, const EllipticOptions &o)
      : ni_(B.ni), nj_(B.nj), w_(std::size_t(B.ni) + 1), X_(B.x), Y_(B.y), o_(o), phi_w_(ni_ + 1, 0.0),
        psi_w_(ni_ + 1, 0.0), phi_bg_(B.node_count(), 0.0), psi_bg_(B.node_count(), 0.0), ea_(nj_ + 1), eb_(nj_ + 1) {
    for (int j = 0; j <= nj_; ++j) {
      ea_[j] = std::exp(-o.decay_a * j);
      eb_[j] = std::exp(-o.decay_b * j);
    }
    for (auto *v : {&a_, &b_, &c_, &rx_, &ry_}) v->assign(std::max(ni_, nj_), 0.0);
    if (o.background_control) background(B.name);
    if (o.orthogonality_control) wall_setup();
  }

  // One iteration: wall controls, j-line sweep, i-line sweep; returns the
  // largest node move relative to the local j spacing (inf if non-finite).
  double iterate() {
    if (o_.orthogonality_control) update_wall_controls();
    return std::sqrt(std::max(sweep_j_lines(), sweep_i_lines()));
  }

private:
  int ni_, nj_;
  std::size_t w_; // row stride
  std::vector<double> &X_, &Y_;
  const EllipticOptions &o_;
  std::vector<double> phi_w_, psi_w_;   // wall corrections Δφ(i), Δψ(i), decaying from j = 0
  std::vector<double> phi_bg_, psi_bg_; // background controls per node
  std::vector<double> ea_, eb_;         // e^{−a j}, e^{−b j}
  std::vector<double> S_, tx_, ty_;     // wanted first-cell height; wall-derivative target T
  std::vector<double> weight_;          // wall-control weight per j = 0 node
  std::vector<double> nx_, ny_;         // wanted unit j-line directions at j = 0
  std::vector<double> a_, b_, c_, rx_, ry_; // line workspace

  std::size_t id(int i, int j) const { return std::size_t(i) + w_ * std::size_t(j); }

  // φ, ψ solving the discrete TTM equations exactly on the initial grid
  // (2x2 system per node), limited to ±background_limit about the 1D
  // spacing-ratio values −2(d₊ − d₋)/(d₊ + d₋), then filtered.
  void background(const std::string &name) {
    const double *X = X_.data(), *Y = Y_.data();
    const double m = o_.background_limit;
    for (int j = 1; j < nj_; ++j)
      for (int i = 1; i < ni_; ++i) {
        const std::size_t p = id(i, j), w = w_;
        const double xx = 0.5 * (X[p + 1] - X[p - 1]), yx = 0.5 * (Y[p + 1] - Y[p - 1]);
        const double xe = 0.5 * (X[p + w] - X[p - w]), ye = 0.5 * (Y[p + w] - Y[p - w]);
        const double xxx = X[p + 1] - 2 * X[p] + X[p - 1], yxx = Y[p + 1] - 2 * Y[p] + Y[p - 1];
        const double xee = X[p + w] - 2 * X[p] + X[p - w], yee = Y[p + w] - 2 * Y[p] + Y[p - w];
        const double xxe = 0.25 * (X[p + w + 1] - X[p - w + 1] - X[p + w - 1] + X[p - w - 1]);
        const double yxe = 0.25 * (Y[p + w + 1] - Y[p - w + 1] - Y[p + w - 1] + Y[p - w - 1]);
        const double al = xe * xe + ye * ye, be = xx * xe + yx * ye, ga = xx * xx + yx * yx, J = xx * ye - xe * yx;
        if (!(J > 0))
          throw std::runtime_error("elliptic_smooth: block '" + name + "': initial grid has Jacobian " + num(J) +
                                   " at node (" + std::to_string(i) + "," + std::to_string(j) + ")");
        const double Rx = -(al * xxx - 2 * be * xxe + ga * xee), Ry = -(al * yxx - 2 * be * yxe + ga * yee);
        auto dist = [&](std::size_t q) { return std::hypot(X[q] - X[p], Y[q] - Y[p]); };
        const double dip = dist(p + 1), dim = dist(p - 1), djp = dist(p + w), djm = dist(p - w);
        const double phi1 = -2 * (dip - dim) / (dip + dim), psi1 = -2 * (djp - djm) / (djp + djm);
        phi_bg_[p] = std::clamp((Rx * ye - Ry * xe) / (al * J), phi1 - m, phi1 + m);
        psi_bg_[p] = std::clamp((xx * Ry - yx * Rx) / (ga * J), psi1 - m, psi1 + m);
      }
    std::vector<double> g;
    for (int pass = 0; pass < o_.background_smoothing; ++pass)
      for (auto *f : {&phi_bg_, &psi_bg_}) { // (1,2,1)/4 in i, then in j
        g = *f;
        for (int j = 1; j < nj_; ++j)
          for (int i = 2; i < ni_ - 1; ++i) g[id(i, j)] = 0.25 * ((*f)[id(i - 1, j)] + 2 * (*f)[id(i, j)] + (*f)[id(i + 1, j)]);
        for (int j = 2; j < nj_ - 1; ++j)
          for (int i = 1; i < ni_; ++i) (*f)[id(i, j)] = 0.25 * (g[id(i, j - 1)] + 2 * g[id(i, j)] + g[id(i, j + 1)]);
        for (int i = 1; i < ni_; ++i) {
          (*f)[id(i, 1)] = g[id(i, 1)];
          (*f)[id(i, nj_ - 1)] = g[id(i, nj_ - 1)];
        }
      }
  }

  void wall_setup() {
    const int n = ni_ + 1;
    check_size(o_.wall_spacing_per_node, n, "wall_spacing_per_node");
    check_size(o_.wall_control_weight, n, "wall_control_weight");
    check_size(o_.wall_normal_x, n, "wall_normal_x");
    check_size(o_.wall_normal_y, n, "wall_normal_y");
    if (o_.wall_normal_x.empty() != o_.wall_normal_y.empty())
      throw std::runtime_error("elliptic_smooth: give both wall_normal_x and wall_normal_y or neither");
    S_ = o_.wall_spacing_per_node.empty() ? std::vector<double>(n, o_.wall_spacing) : o_.wall_spacing_per_node;
    weight_ = o_.wall_control_weight.empty() ? std::vector<double>(n, 1.0) : o_.wall_control_weight;
    nx_.resize(n);
    ny_.resize(n);
    tx_.resize(n);
    ty_.resize(n);
    for (int i = 0; i <= ni_; ++i) {
      if (!(S_[i] > 0)) throw std::runtime_error("elliptic_smooth: wall spacing " + num(S_[i]) + " at i = " + std::to_string(i));
      if (!(weight_[i] >= 0 && weight_[i] <= 1))
        throw std::runtime_error("elliptic_smooth: wall_control_weight " + num(weight_[i]) + " at i = " + std::to_string(i));
      const int ip = std::min(i + 1, ni_), im = std::max(i - 1, 0);
      const double tx = X_[id(ip, 0)] - X_[id(im, 0)], ty = Y_[id(ip, 0)] - Y_[id(im, 0)], l = std::hypot(tx, ty);
      if (!(l > 0)) throw std::runtime_error("elliptic_smooth: coincident j = 0 nodes around i = " + std::to_string(i));
      nx_[i] = -ty / l; // r_ξ turned +90°
      ny_[i] = tx / l;
      if (!o_.wall_normal_x.empty()) {
        const double ux = o_.wall_normal_x[i], uy = o_.wall_normal_y[i], ul = std::hypot(ux, uy);
        if (!(ul > 0) || ux * nx_[i] + uy * ny_[i] <= 0)
          throw std::runtime_error("elliptic_smooth: wall normal (" + num(ux) + ", " + num(uy) + ") at i = " +
                                   std::to_string(i) + " is zero or points into the wall");
        nx_[i] = ux / ul;
        ny_[i] = uy / ul;
      }
      // Initial target: derivative at j = 0 of a geometric distribution of the
      // initial grid's ratio r whose first cell is S (cubic through 4 nodes).
      const double d1 = std::hypot(X_[id(i, 1)] - X_[id(i, 0)], Y_[id(i, 1)] - Y_[id(i, 0)]);
      const double d2 = std::hypot(X_[id(i, 2)] - X_[id(i, 1)], Y_[id(i, 2)] - Y_[id(i, 1)]);
      const double r = std::clamp(d2 / d1, 0.5, 2.0), mag = S_[i] * (11 - 7 * r + 2 * r * r) / 6;
      tx_[i] = mag * nx_[i];
      ty_[i] = mag * ny_[i];
    }
  }

  void update_wall_controls() {
    for (int i = 1; i < ni_; ++i) {
      if (weight_[i] <= 0) continue;
      // Feedback of the first cell a = r(i,1) − r(i,0) onto T: at a fixed
      // point a = S n. Steps of at most |T|/4; T kept within a factor 2 of S
      // and 45° of n (no wind-up).
      const double ax = X_[id(i, 1)] - X_[id(i, 0)], ay = Y_[id(i, 1)] - Y_[id(i, 0)];
      const double tl = std::hypot(tx_[i], ty_[i]), gain = o_.wall_feedback * tl / std::hypot(ax, ay);
      double cx = gain * (S_[i] * nx_[i] - ax), cy = gain * (S_[i] * ny_[i] - ay);
      const double cl = std::hypot(cx, cy);
      if (cl > 0.25 * tl) { cx *= 0.25 * tl / cl; cy *= 0.25 * tl / cl; }
      const double txn = tx_[i] + cx, tyn = ty_[i] + cy;
      const double tn = std::clamp(txn * nx_[i] + tyn * ny_[i], 0.5 * S_[i], 2.0 * S_[i]);
      const double tt = std::clamp(-txn * ny_[i] + tyn * nx_[i], -tn, tn);
      tx_[i] = tn * nx_[i] - tt * ny_[i];
      ty_[i] = tn * ny_[i] + tt * nx_[i];
    }
    const double lim = 2 * o_.control_limit;
    for (int i = 1; i < ni_; ++i) {
      // Sorenson: TTM equations at the wall with r_η = T, r_ξη from T, r_ηη
      // one-sided, solved for the controls; less the background at j = 1.
      const double xe = tx_[i], ye = ty_[i];
      const double xx = 0.5 * (X_[id(i + 1, 0)] - X_[id(i - 1, 0)]), yx = 0.5 * (Y_[id(i + 1, 0)] - Y_[id(i - 1, 0)]);
      const double xxx = X_[id(i + 1, 0)] - 2 * X_[id(i, 0)] + X_[id(i - 1, 0)];
      const double yxx = Y_[id(i + 1, 0)] - 2 * Y_[id(i, 0)] + Y_[id(i - 1, 0)];
      const double xxe = 0.5 * (tx_[i + 1] - tx_[i - 1]), yxe = 0.5 * (ty_[i + 1] - ty_[i - 1]);
      const double xee = 0.5 * (-7 * X_[id(i, 0)] + 8 * X_[id(i, 1)] - X_[id(i, 2)]) - 3 * xe;
      const double yee = 0.5 * (-7 * Y_[id(i, 0)] + 8 * Y_[id(i, 1)] - Y_[id(i, 2)]) - 3 * ye;
      const double al = xe * xe + ye * ye, be = xx * xe + yx * ye, ga = xx * xx + yx * yx, J = xx * ye - xe * yx;
      const double Rx = -(al * xxx - 2 * be * xxe + ga * xee), Ry = -(al * yxx - 2 * be * yxe + ga * yee);
      double phi = (Rx * ye - Ry * xe) / (al * J) - phi_bg_[id(i, 1)];
      double psi = (xx * Ry - yx * Rx) / (ga * J) - psi_bg_[id(i, 1)];
      if (!std::isfinite(phi) || !std::isfinite(psi)) phi = psi = 0.0;
      phi = weight_[i] * std::clamp(phi, -lim, lim);
      psi = weight_[i] * std::clamp(psi, -lim, lim);
      phi_w_[i] += o_.control_relaxation * (phi - phi_w_[i]);
      psi_w_[i] += o_.control_relaxation * (psi - psi_w_[i]);
    }
  }

  // Metric coefficients and controls at interior node (i,j); b* = 2β r_ξη.
  struct Local { double al, ga, phi, psi, bx, by; };
  Local local(int i, int j) const {
    const std::size_t p = id(i, j), w = w_;
    const double *X = X_.data(), *Y = Y_.data();
    const double xx = 0.5 * (X[p + 1] - X[p - 1]), yx = 0.5 * (Y[p + 1] - Y[p - 1]);
    const double xe = 0.5 * (X[p + w] - X[p - w]), ye = 0.5 * (Y[p + w] - Y[p - w]);
    const double be = xx * xe + yx * ye;
    const double xxe = 0.25 * (X[p + w + 1] - X[p - w + 1] - X[p + w - 1] + X[p - w - 1]);
    const double yxe = 0.25 * (Y[p + w + 1] - Y[p - w + 1] - Y[p + w - 1] + Y[p - w - 1]);
    const double lim = o_.control_limit;
    const double phi = std::clamp(phi_bg_[p] + phi_w_[i] * ea_[j], -lim, lim);
    const double psi = std::clamp(psi_bg_[p] + psi_w_[i] * eb_[j], -lim, lim);
    return {xe * xe + ye * ye, xx * xx + yx * yx, phi, psi, 2 * be * xxe, 2 * be * yxe};
  }

  // The node's move; returns its square relative to the shorter j spacing
  // (squares: three hypot calls per node were a fifth of the smoothing's
  // time; the sweeps take the largest and iterate() its root).
  double relax(int i, int j, double xs, double ys) {
    const std::size_t p = id(i, j);
    const double dx = o_.relaxation * (xs - X_[p]), dy = o_.relaxation * (ys - Y_[p]);
    const double ux = X_[p + w_] - X_[p], uy = Y_[p + w_] - Y_[p], lx = X_[p] - X_[p - w_], ly = Y_[p] - Y_[p - w_];
    const double d2 = std::min(ux * ux + uy * uy, lx * lx + ly * ly);
    X_[p] += dx;
    Y_[p] += dy;
    const double c2 = (dx * dx + dy * dy) / d2;
    return std::isfinite(c2) ? c2 : HUGE_VAL;
  }

  // Implicit along j at fixed i: γ(1−ψ/2) r_{j−1} − 2(α+γ) r + γ(1+ψ/2) r_{j+1}
  //   = −α(r_{i+1} + r_{i−1}) − αφ(r_{i+1} − r_{i−1})/2 + 2β r_ξη.
  double sweep_j_lines() {
    double change = 0.0;
    const int n = nj_ - 1;
    for (int i = 1; i < ni_; ++i) {
      for (int q = 0; q < n; ++q) {
        const Local L = local(i, q + 1);
        const std::size_t p = id(i, q + 1);
        a_[q] = L.ga * (1 - 0.5 * L.psi);
        b_[q] = -2 * (L.al + L.ga);
        c_[q] = L.ga * (1 + 0.5 * L.psi);
        rx_[q] = -L.al * (X_[p + 1] + X_[p - 1]) - 0.5 * L.al * L.phi * (X_[p + 1] - X_[p - 1]) + L.bx;
        ry_[q] = -L.al * (Y_[p + 1] + Y_[p - 1]) - 0.5 * L.al * L.phi * (Y_[p + 1] - Y_[p - 1]) + L.by;
      }
      rx_[0] -= a_[0] * X_[id(i, 0)];
      ry_[0] -= a_[0] * Y_[id(i, 0)];
      rx_[n - 1] -= c_[n - 1] * X_[id(i, nj_)];
      ry_[n - 1] -= c_[n - 1] * Y_[id(i, nj_)];
      thomas2(a_, b_, c_, rx_, ry_, n);
      for (int q = 0; q < n; ++q) change = std::max(change, relax(i, q + 1, rx_[q], ry_[q]));
    }
    return change;
  }

  // Implicit along i at fixed j, the same equation with the roles swapped.
  double sweep_i_lines() {
    double change = 0.0;
    const int n = ni_ - 1;
    for (int j = 1; j < nj_; ++j) {
      for (int q = 0; q < n; ++q) {
        const Local L = local(q + 1, j);
        const std::size_t p = id(q + 1, j);
        a_[q] = L.al * (1 - 0.5 * L.phi);
        b_[q] = -2 * (L.al + L.ga);
        c_[q] = L.al * (1 + 0.5 * L.phi);
        rx_[q] = -L.ga * (X_[p + w_] + X_[p - w_]) - 0.5 * L.ga * L.psi * (X_[p + w_] - X_[p - w_]) + L.bx;
        ry_[q] = -L.ga * (Y_[p + w_] + Y_[p - w_]) - 0.5 * L.ga * L.psi * (Y_[p + w_] - Y_[p - w_]) + L.by;
      }
      rx_[0] -= a_[0] * X_[id(0, j)];
      ry_[0] -= a_[0] * Y_[id(0, j)];
      rx_[n - 1] -= c_[n - 1] * X_[id(ni_, j)];
      ry_[n - 1] -= c_[n - 1] * Y_[id(ni_, j)];
      thomas2(a_, b_, c_, rx_, ry_, n);
      for (int q = 0; q < n; ++q) change = std::max(change, relax(q + 1, j, rx_[q], ry_[q]));
    }
    return change;
  }
};

} // namespace

EllipticResult elliptic_smooth(const Block &initial, const EllipticOptions &o) {
  const std::string blk = "elliptic_smooth: block '" + initial.name + "'";
  if (initial.nk != 0) throw std::runtime_error(blk + " is 3D (nk = " + std::to_string(initial.nk) + ")");
  if (initial.ni < 3 || initial.nj < 3)
    throw std::runtime_error(blk + " too small: " + std::to_string(initial.ni) + " x " + std::to_string(initial.nj) +
                             " cells (need >= 3 x 3)");
  if (initial.x.size() != initial.node_count() || initial.y.size() != initial.node_count())
    throw std::runtime_error(blk + " has " + std::to_string(initial.x.size()) + " coordinates for " +
                             std::to_string(initial.node_count()) + " nodes");
  if (o.max_iterations < 0) throw std::runtime_error("elliptic_smooth: max_iterations " + std::to_string(o.max_iterations));
  if (!(o.tolerance >= 0)) throw std::runtime_error("elliptic_smooth: tolerance " + num(o.tolerance));
  if (!(o.relaxation > 0 && o.relaxation < 2))
    throw std::runtime_error("elliptic_smooth: relaxation " + num(o.relaxation) + " not in (0,2)");
  if (!(o.control_relaxation >= 0 && o.control_relaxation <= 1))
    throw std::runtime_error("elliptic_smooth: control_relaxation " + num(o.control_relaxation) + " not in [0,1]");
  if (!(o.control_limit >= 0 && o.control_limit <= 2))
    throw std::runtime_error("elliptic_smooth: control_limit " + num(o.control_limit) + " not in [0,2]");
  if (!(o.decay_a >= 0) || !(o.decay_b >= 0))
    throw std::runtime_error("elliptic_smooth: decay factors " + num(o.decay_a) + ", " + num(o.decay_b) + " must be >= 0");
  if (!(o.wall_feedback >= 0 && o.wall_feedback <= 1))
    throw std::runtime_error("elliptic_smooth: wall_feedback " + num(o.wall_feedback) + " not in [0,1]");
  if (!(o.background_limit >= 0)) throw std::runtime_error("elliptic_smooth: background_limit " + num(o.background_limit));
  if (o.background_smoothing < 0)
    throw std::runtime_error("elliptic_smooth: background_smoothing " + std::to_string(o.background_smoothing));
  if (o.orthogonality_control && o.wall_spacing_per_node.empty() && !(o.wall_spacing > 0))
    throw std::runtime_error("elliptic_smooth: wall_spacing " + num(o.wall_spacing));

  EllipticResult res;
  res.block = initial;
  Solver s(res.block, o);
  double change = 0.0;
  int it = 0;
  while (it < o.max_iterations) {
    change = s.iterate();
    ++it;
    if (!std::isfinite(change)) throw std::runtime_error(blk + " diverged at iteration " + std::to_string(it));
    if (change < o.tolerance) break;
  }
  res.iterations = it;
  res.final_change = change;
  return res;
}

} // namespace sdeu
