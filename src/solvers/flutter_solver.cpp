// The p-k and k (V-g) solutions of flutter_solver.hpp.
#include "solvers/flutter_solver.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace sdeu {

namespace {

using cplx = std::complex<double>;
using Mat = Eigen::MatrixXcd;
using Vecc = Eigen::VectorXcd;
constexpr double kMinFrequency = 1e-3; // omega/omega_alpha below this: a static (divergence) root
// a damping change over one step below this is round-off (an undamped branch), not a crossing
constexpr double kMinChange = 1e-9;

double clamp_damping(double re, double im) {
  if (im < 1e-9) return re > 0 ? 10.0 : -10.0;
  return std::clamp(2.0 * re / im, -10.0, 10.0);
}

bool outside(const GafTable &gaf, double k) { return k < gaf.k_min() - 1e-12 || k > gaf.k_max() + 1e-12; }

// eigenvalues lambda of K_s^-1 [M_s + A(k)/(2 pi mu kb^2)] (k method), and
// their unit eigenvectors (the mode shapes, for following the branches)
Vecc vg_eigenvalues(const FlutterStructure &s, const GafTable &gaf, double k_red, Mat *vectors = nullptr) {
  const double kb = 0.5 * k_red;
  const Mat a = s.aero(gaf.at(k_red));
  const Mat m = s.mass + a / (2.0 * M_PI * s.mu * kb * kb);
  Eigen::ComplexEigenSolver<Mat> es(s.stiffness.inverse() * m, vectors != nullptr);
  if (vectors) *vectors = es.eigenvectors().colwise().normalized();
  return es.eigenvalues();
}

// modal assurance criterion |u^H v|^2 (unit vectors): 1 for the same shape
double mac(const Vecc &u, const Vecc &v) { return std::norm(u.dot(v)); }

// The order of the new eigenvalues that follows the previous shapes: the
// permutation of largest total MAC (all of them up to 6 DOFs, greedy beyond).
std::vector<int> follow_shapes(const Mat &previous, const Mat &shapes) {
  const int n = int(shapes.cols());
  std::vector<int> best(n);
  std::iota(best.begin(), best.end(), 0);
  auto total = [&](const std::vector<int> &perm) {
    double t = 0.0;
    for (int b = 0; b < n; ++b) t += mac(previous.col(b), shapes.col(perm[b]));
    return t;
  };
  if (n <= 6) {
    std::vector<int> perm = best;
    double top = total(best);
    while (std::next_permutation(perm.begin(), perm.end()))
      if (total(perm) > top) top = total(perm), best = perm;
    return best;
  }
  std::vector<bool> used(n, false);
  for (int b = 0; b < n; ++b) {
    int pick = -1;
    for (int c = 0; c < n; ++c)
      if (!used[c] && (pick < 0 || mac(previous.col(b), shapes.col(c)) > mac(previous.col(b), shapes.col(pick)))) pick = c;
    best[b] = pick, used[pick] = true;
  }
  return best;
}

BranchPoint vg_point(const FlutterStructure &s, const GafTable &gaf, double k_red, cplx lambda) {
  BranchPoint b;
  b.k_red = k_red;
  b.frequency_ratio = 1.0 / std::sqrt(lambda.real());
  b.damping = lambda.imag() / lambda.real();
  b.reduced_speed = b.frequency_ratio / (0.5 * k_red);
  b.speed_index = b.reduced_speed / std::sqrt(s.mu);
  b.extrapolated = outside(gaf, k_red);
  return b;
}

FlutterResult solve_k(const FlutterStructure &s, const GafTable &gaf, const FlutterOptions &o) {
  FlutterResult r;
  r.method = "k";
  const auto w = structural_frequencies(s);
  const int nb = int(s.dofs());
  const double ur_min = o.speed_min * std::sqrt(s.mu), ur_max = o.speed_max * std::sqrt(s.mu);
  // k_red = 2 w / U_r: cover the sweep's speeds for frequencies 0.05 w_1 ... 2 w_2
  const double k_hi = 4.0 * w.back() / ur_min, k_lo = 0.1 * w[0] / ur_max;
  const int n = 8 * o.speeds;
  std::vector<double> ks(n);
  for (int i = 0; i < n; ++i) ks[i] = k_hi * std::pow(k_lo / k_hi, double(i) / (n - 1));
  // branches followed by their mode shapes (MAC to the previous k), which
  // stay apart where the two lambda pass close to each other
  std::vector<std::vector<cplx>> lam(nb);
  Mat shapes, previous;
  for (int i = 0; i < n; ++i) {
    const Vecc l = vg_eigenvalues(s, gaf, ks[i], &shapes);
    std::vector<int> order(nb);
    std::iota(order.begin(), order.end(), 0);
    if (i == 0) // branch 0: the lowest frequency (largest lambda)
      std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return l(x).real() > l(y).real(); });
    else
      order = follow_shapes(previous, shapes);
    Mat sorted(shapes.rows(), nb);
    for (int b = 0; b < nb; ++b) sorted.col(b) = shapes.col(order[b]), lam[b].push_back(l(order[b]));
    previous = sorted;
  }
  r.branches.resize(nb);
  for (int b = 0; b < nb; ++b) {
    for (int i = 0; i < n; ++i) {
      if (lam[b][i].real() <= 0) continue; // no real frequency
      const BranchPoint p = vg_point(s, gaf, ks[i], lam[b][i]);
      if (p.speed_index >= o.speed_min && p.speed_index <= o.speed_max) r.branches[b].push_back(p);
    }
    // upward g crossings as the speed grows (k falls): bisection in k
    for (int i = 1; i < n; ++i) {
      const cplx l0 = lam[b][i - 1], l1 = lam[b][i];
      if (l0.real() <= 0 || l1.real() <= 0) continue;
      const double g0 = l0.imag() / l0.real(), g1 = l1.imag() / l1.real();
      // (a branch the air does not damp has g ~ 1e-16 of either sign: no crossing)
      if (!(g0 < 0 && g1 >= 0 && g1 - g0 > kMinChange)) continue;
      double klo = ks[i], khi = ks[i - 1]; // g(khi) < 0 <= g(klo)
      cplx llo = l1, lhi = l0;
      BranchPoint best = vg_point(s, gaf, klo, llo);
      for (int it = 0; it < 200; ++it) {
        const double km = 0.5 * (klo + khi);
        const Vecc l = vg_eigenvalues(s, gaf, km);
        const cplx guess = 0.5 * (llo + lhi);
        cplx lm = l(0);
        for (Eigen::Index c = 1; c < l.size(); ++c)
          if (std::abs(l(c) - guess) < std::abs(lm - guess)) lm = l(c);
        if (lm.imag() / lm.real() < 0) khi = km, lhi = lm;
        else klo = km, llo = lm;
        const BranchPoint a = vg_point(s, gaf, klo, llo), c = vg_point(s, gaf, khi, lhi);
        best = a;
        if (std::abs(a.speed_index - c.speed_index) < o.speed_tol * a.speed_index) break;
      }
      if (best.frequency_ratio < kMinFrequency) continue;
      if (best.speed_index < o.speed_min || best.speed_index > o.speed_max) continue;
      r.flutter.push_back({b, best.speed_index, best.reduced_speed, best.frequency_ratio, best.k_red, best.extrapolated});
    }
  }
  return r;
}

FlutterResult solve_pk(const FlutterStructure &s, const GafTable &gaf, const FlutterOptions &o) {
  FlutterResult r;
  r.method = "pk";
  const auto w = structural_frequencies(s);
  const double sq = std::sqrt(s.mu);
  const int nb = int(s.dofs());
  r.branches.resize(nb);
  for (int b = 0; b < nb; ++b) {
    std::vector<cplx> ps;
    std::vector<double> vs;
    for (int i = 0; i < o.speeds; ++i) {
      const double v = o.speed_min + (o.speed_max - o.speed_min) * i / std::max(1, o.speeds - 1);
      cplx guess = ps.empty() ? cplx(0.0, w[b]) : ps.back();
      if (ps.size() >= 2) guess = ps.back() + (ps.back() - ps[ps.size() - 2]) * (v - vs.back()) / (vs.back() - vs[vs.size() - 2]);
      double k = 0;
      cplx p;
      try {
        p = pk_eigenvalue(s, gaf, v * sq, guess, &k);
      } catch (const std::exception &) {
        break; // the branch is lost (no matched k): stop tracking it
      }
      BranchPoint bp;
      bp.speed_index = v, bp.reduced_speed = v * sq, bp.frequency_ratio = p.imag(), bp.k_red = k;
      bp.damping = clamp_damping(p.real(), p.imag());
      bp.extrapolated = outside(gaf, k);
      r.branches[b].push_back(bp);
      // an upward zero crossing of Re p at a frequency > 0: bisection in speed
      if (!ps.empty() && ps.back().real() <= 0 && p.real() > 0 && p.real() - ps.back().real() > kMinChange * std::abs(p) &&
          p.imag() > kMinFrequency && ps.back().imag() > kMinFrequency) {
        double lo = vs.back(), hi = v, kf = k;
        cplx plo = ps.back(), phi = p;
        try {
          while (hi - lo > o.speed_tol * hi) {
            const double m = 0.5 * (lo + hi);
            const cplx pm = pk_eigenvalue(s, gaf, m * sq, 0.5 * (plo + phi), nullptr);
            if (pm.real() <= 0) lo = m, plo = pm;
            else hi = m, phi = pm;
          }
          plo = pk_eigenvalue(s, gaf, lo * sq, plo, &kf);
        } catch (const std::exception &) {
          // no matched k inside the bracket: the crossing by linear interpolation of Re p
          const double t = -plo.real() / (phi.real() - plo.real());
          lo = lo + t * (hi - lo), plo = plo + t * (phi - plo), kf = 2.0 * plo.imag() / (lo * sq);
        }
        r.flutter.push_back({b, lo, lo * sq, plo.imag(), kf, outside(gaf, kf)});
      }
      ps.push_back(p), vs.push_back(v);
    }
  }
  return r;
}

} // namespace

std::vector<double> structural_frequencies(const FlutterStructure &s) {
  const Eigen::MatrixXd m = s.mass.real(), k = s.stiffness.real();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(k, m);
  std::vector<double> w;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) w.push_back(std::sqrt(es.eigenvalues()(i)));
  std::sort(w.begin(), w.end());
  return w;
}

std::vector<double> structural_frequencies(const TypicalSection &s) { return structural_frequencies(section_structure(s)); }

cplx pk_eigenvalue(const FlutterStructure &s, const GafTable &gaf, double u_r, cplx p0, double *k_red) {
  const Eigen::Index n = s.dofs();
  const Mat minv = s.mass.inverse(), k = s.stiffness;
  const double q = u_r * u_r / (2.0 * M_PI * s.mu);
  cplx p = p0;
  for (int it = 0; it < 200; ++it) {
    const double kr = 2.0 * std::max(0.0, p.imag()) / u_r;
    const Mat a = s.aero(gaf.at(kr));
    Mat c = Mat::Zero(2 * n, 2 * n);
    c.block(0, n, n, n) = Mat::Identity(n, n);
    c.block(n, 0, n, n) = -minv * (k - q * a);
    Eigen::ComplexEigenSolver<Mat> es(c, false);
    cplx best = es.eigenvalues()(0);
    for (Eigen::Index j = 1; j < 2 * n; ++j) {
      const cplx e = es.eigenvalues()(j);
      // e^{i w t}: the root of the aerodynamics at +k has Im p >= 0
      const bool e_ok = e.imag() > -1e-9, b_ok = best.imag() > -1e-9;
      if ((e_ok && !b_ok) || (e_ok == b_ok && std::abs(e - p) < std::abs(best - p))) best = e;
    }
    const double change = std::abs(best - p);
    p = best;
    if (change < 1e-12 * (1.0 + std::abs(p)) && it > 0) {
      if (k_red) *k_red = 2.0 * std::max(0.0, p.imag()) / u_r;
      return p;
    }
  }
  throw std::runtime_error("p-k: no matched reduced frequency at U/(b w_alpha) = " + std::to_string(u_r));
}

cplx pk_eigenvalue(const TypicalSection &s, const GafTable &gaf, double u_r, cplx p0, double *k_red) {
  return pk_eigenvalue(section_structure(s), gaf, u_r, p0, k_red);
}

double divergence_speed_index(const FlutterStructure &s, const GafTable &gaf) {
  // det(K - q A0) = 0 <=> K^-1 A0 v = (1/q) v: the real positive eigenvalues
  // lambda of K^-1 A0 give q = 1/lambda (A0 may be singular, K is not)
  const Eigen::MatrixXd a = s.aero(gaf.at(0.0)).real(), k = s.stiffness.real();
  Eigen::EigenSolver<Eigen::MatrixXd> es(k.inverse() * a, false);
  double best = -1;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const cplx l = es.eigenvalues()(i);
    if (!(l.real() > 0) || std::abs(l.imag()) > 1e-12 * std::abs(l)) continue;
    const double q = 1.0 / l.real();
    if (best < 0 || q < best) best = q;
  }
  return best < 0 ? -1.0 : std::sqrt(2.0 * M_PI * best); // V^2 = U_r^2/mu = 2 pi q
}

double divergence_speed_index(const TypicalSection &s, const GafTable &gaf) {
  return divergence_speed_index(section_structure(s), gaf);
}

FlutterResult solve_flutter(const TypicalSection &s, const GafTable &gaf, const FlutterOptions &o) {
  check_typical_section(s);
  return solve_flutter(section_structure(s), gaf, o);
}

FlutterResult solve_flutter(const FlutterStructure &s, const GafTable &gaf, const FlutterOptions &o) {
  if (gaf.modes() != s.dofs())
    throw std::invalid_argument("flutter: " + std::to_string(gaf.modes()) + " modes in the GAF table for " +
                                std::to_string(s.dofs()) + " structural DOFs");
  if (!(o.speed_min > 0 && o.speed_max > o.speed_min) || o.speeds < 3)
    throw std::invalid_argument("flutter: speed range " + std::to_string(o.speed_min) + "," +
                                std::to_string(o.speed_max) + " with " + std::to_string(o.speeds) +
                                " points (need 0 < min < max, >= 3 points)");
  FlutterResult r = o.method == FlutterMethod::PK ? solve_pk(s, gaf, o) : solve_k(s, gaf, o);
  std::sort(r.flutter.begin(), r.flutter.end(), [](const auto &x, const auto &y) { return x.speed_index < y.speed_index; });
  const double vd = divergence_speed_index(s, gaf);
  r.divergence_speed_index = vd > 0 && vd <= o.speed_max ? vd : -1.0;
  return r;
}

} // namespace sdeu
