// Sensitivities of the residual, the cell volumes and the loads to grid
// motion, by forward AD (one derivative) through the same residual code:
// the perturbation metrics of Eq. 8 and the inhomogeneous terms of Eq. 13
// (the motion source S̃⁽²⁾) without a line of hand-linearised metrics.
//
// With x = x̄ + x̃e^{iωt}, q = q̄ + q̃e^{iωt}, the semi-discrete d(Vq)/dt + R(q,x,ẋ) = 0
// gives, to first order,
//   (∂R/∂q + iωV̄) q̃ = −[ ∂R/∂x·x̃ + iω (∂R/∂ẋ·x̃ + (∂V/∂x·x̃) q̄) ]
// and the loads L(q,x,ẋ) perturb as
//   L̃ = ∂L/∂q·q̃ + ∂L/∂x·x̃ + iω ∂L/∂ẋ·x̃.
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>
#include <stdexcept>
#include <vector>

#include "jacobian/vortex_coupling.hpp"
#include "physics/loads.hpp"
#include "physics/surface.hpp"

namespace sdeu {

using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;

inline std::vector<Dual> make_dual(const std::vector<double> &x, const std::vector<double> *dx, double scale = 1.0) {
  std::vector<Dual> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    out[i] = Dual(x[i], Eigen::Matrix<double, 1, 1>(dx ? scale * (*dx)[i] : 0.0));
  return out;
}

inline double tangent(const Dual &x) { return x.derivatives().size() ? x.derivatives()[0] : 0.0; }

// The three real vectors of the motion source of one mode:
//   dR_dx    = ∂R/∂x·x̃, dR_dxdot = ∂R/∂ẋ·x̃, dV_q = (∂V/∂x·x̃) q̄ (per cell, NV values).
struct MotionSource {
  std::vector<double> dR_dx, dR_dxdot, dV_q;
};

// The motion sources of all modes from one pass over the faces. The grid
// enters a face flux only through its area vector S_f and its grid flux
// g_f = ẋ_f·S_f (physics/residual.hpp: the MUSCL stencil is by index, the
// limiter's ε fixed per face), so by the chain rule
//   ∂R/∂x·x̃ = Σ_f ±(∂F_f/∂S_f · S̃_f + ∂F_f/∂g_f · g̃_f),
// with S̃_f, g̃_f the perturbation metrics of the mode (Eq. 8). One forward-AD
// pass with D + 1 directions gives ∂F_f/∂(S_f, g_f) at the mean state; each
// mode then costs only its perturbation metrics, by forward AD of the
// geometry with two directions: slot 0 moves the nodes by x̃ (metrics and
// volumes), slot 1 gives them the velocity x̃ (face velocities, grid
// fluxes). The face velocities are zero on the mean grid, so slot 0 sees no
// grid flux, as ∂R/∂x at ẋ = 0 should.
// `mean`: the geometry of X when the caller has it (compute_geometry(conn,
// X), a FlowProblem's geom), else computed here.
template <int D>
std::vector<MotionSource> motion_sources(const Connectivity &conn, const Scheme<D> &s, const std::vector<double> &X,
                                         const std::vector<double> &q,
                                         const std::vector<std::vector<double>> &dX,
                                         const Geometry<double> *mean = nullptr) {
  constexpr int NV = D + 2, NG = D + 1; // NG: S_0..S_{D-1}, g
  using ADg = Eigen::AutoDiffScalar<Eigen::Matrix<double, NG, 1>>;
  using Dual2 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 2, 1>>;
  const std::size_t nf = conn.faces.size();
  Geometry<double> own;
  if (!mean) own = compute_geometry<double>(conn, X.data()), mean = &own;
  // Γ held (its own motion sensitivity is added by the caller through the
  // rank-one coupling, vortex_coupling.hpp)
  const double gamma = circulation<D, double>(conn, s, *mean, q.data());
  // ∂F_f/∂(S_f, g_f) of face fi into J (NV × NG, column-major)
  const auto face_sensitivity = [&](std::size_t fi, double *J) {
    const Geometry<double> &g = *mean;
    const Face &f = conn.faces[fi];
    State<double, D> st[4];
    for (int k = 0; k < 4; ++k)
      if (f.cell[k] != kNoCell) st[k] = load_state<D>(q.data(), f.cell[k]);
    Point<ADg> S{{ADg(g.area[fi][0]), ADg(g.area[fi][1]), ADg(g.area[fi][2])}};
    for (int d = 0; d < D; ++d) S[d] = ADg(g.area[fi][d], NG, d);
    const ADg gf(g.grid_flux[fi], NG, D);
    const State<ADg, D> F = face_flux<D, ADg, double>(s, f.boundary, f.cell[0] != kNoCell ? &st[0] : nullptr, st[1],
                                              f.cell[2] != kNoCell ? &st[2] : nullptr,
                                              f.cell[3] != kNoCell ? &st[3] : nullptr, S, gf, s.limiter_eps[fi],
                                              promote_state<D, ADg>(far_stream<D, double>(s, fi, gamma)));
    for (int m = 0; m < NV; ++m)
      for (int c = 0; c < NG; ++c) J[c * NV + m] = F[m].derivatives().size() ? F[m].derivatives()[c] : 0.0;
  };
  // More than one mode: the face sensitivities once for all of them (NV ×
  // NG doubles a face, 100 MB on the LANN grid); one mode: each face's
  // computed where the mode's loop needs it, and nothing stored
  const bool stored = dX.size() > 1;
  std::vector<double> dF(stored ? nf * NV * NG : 0);
  if (stored)
    for (std::size_t fi = 0; fi < nf; ++fi) face_sensitivity(fi, dF.data() + fi * NV * NG);
  // the far-field vortex: Γ moves with the wall metrics, and R with Γ
  // (vortex_coupling.hpp): ∂R/∂x·x̃ gains u·(∂Γ/∂(S,g) of the wall faces · (S̃, g̃))
  RankOneTerm vortex;
  if (s.vortex.on) vortex = vortex_coupling<D>(conn, s, *mean, q.data());
  const int up = up_axis<D>();
  const double rho = s.q_inf[kDensity], ux = s.q_inf[kMomentum] / rho, uup = s.q_inf[kMomentum + up] / rho;
  const double ru2 = rho * (ux * ux + uup * uup);
  std::vector<MotionSource> out;
  std::vector<Dual2> Xd(X.size()), Xdot(X.size());
  for (const auto &dx : dX) {
    if (dx.size() != X.size()) throw std::runtime_error("motion_sources: a grid perturbation of the wrong size");
    for (std::size_t i = 0; i < X.size(); ++i) {
      Xd[i] = Dual2(X[i], Eigen::Vector2d(dx[i], 0.0));
      Xdot[i] = Dual2(0.0, Eigen::Vector2d(0.0, dx[i]));
    }
    // the perturbation metrics face by face and cell by cell, as
    // compute_geometry<Dual2> would make them, without storing its arrays
    MotionSource m;
    m.dR_dx.assign(q.size(), 0.0);
    m.dR_dxdot.assign(q.size(), 0.0);
    m.dV_q.resize(q.size());
    auto slot = [](const Dual2 &v, int k) { return v.derivatives().size() ? v.derivatives()[k] : 0.0; };
    double dgamma[2] = {0.0, 0.0}; // ∂Γ/∂x·x̃, ∂Γ/∂ẋ·x̃
    for (std::size_t fi = 0; fi < nf; ++fi) {
      const Face &f = conn.faces[fi];
      const Point<Dual2> Sd = face_area_vector(conn, f, Xd.data());
      const Dual2 gd = face_grid_flux(conn, f, Sd, Xd.data(), Xdot.data());
      double pert[2][NG]; // (S̃, g̃) of slot 0 (x̃) and slot 1 (ẋ = x̃)
      for (int k = 0; k < 2; ++k) {
        for (int d = 0; d < D; ++d) pert[k][d] = slot(Sd[d], k);
        pert[k][D] = slot(gd, k);
      }
      double Jf[NV * NG];
      const double *J = stored ? dF.data() + fi * NV * NG : Jf;
      if (!stored) face_sensitivity(fi, Jf);
      if (!vortex.empty() && f.boundary == int(BoundaryKind::Wall))
        for (int k = 0; k < 2; ++k)
          for (int c = 0; c < NG; ++c) // wall_circulation: (F_up u_x − F_x u_up)/(ρ∞U∞²)
            dgamma[k] += (-uup * J[c * NV + kMomentum] + ux * J[c * NV + kMomentum + up]) / ru2 * pert[k][c];
      for (int r = 0; r < NV; ++r) {
        double t0 = 0.0, t1 = 0.0;
        for (int c = 0; c < NG; ++c) t0 += J[c * NV + r] * pert[0][c], t1 += J[c * NV + r] * pert[1][c];
        m.dR_dx[NV * f.cell[1] + r] += t0, m.dR_dxdot[NV * f.cell[1] + r] += t1;
        if (f.cell[2] != kNoCell) m.dR_dx[NV * f.cell[2] + r] -= t0, m.dR_dxdot[NV * f.cell[2] + r] -= t1;
      }
    }
    // on a rank's part (parallel/distributed_problem.hpp) Γ is the sum of every rank's wall faces, so are its changes
    if (!vortex.empty() && s.vortex.sum_over_ranks)
      for (double &dg : dgamma) dg = s.vortex.sum_over_ranks(dg);
    for (std::size_t i = 0; i < vortex.u.size(); ++i)
      m.dR_dx[i] += vortex.u[i] * dgamma[0], m.dR_dxdot[i] += vortex.u[i] * dgamma[1];
    for (std::size_t c = 0; c < conn.cells; ++c) {
      const double dV = slot(cell_volume(conn, c, Xd.data()), 0);
      for (int k = 0; k < NV; ++k) m.dV_q[NV * c + k] = dV * q[NV * c + k];
    }
    out.push_back(std::move(m));
  }
  return out;
}

template <int D>
MotionSource motion_source(const Connectivity &conn, const Scheme<D> &s, const std::vector<double> &X,
                           const std::vector<double> &q, const std::vector<double> &dX) {
  return motion_sources<D>(conn, s, X, q, {dX})[0];
}

// Directional derivative of the loads (and surface pressure) along
// (δq, δx, δẋ) at the mean state; any of the directions may be null.
template <int D> struct LoadTangent {
  double CL, CD, CM;
  std::vector<double> cp;                 // per wall face, the order of surface_pressure
  std::vector<double> generalized_force;  // Q_ij of mode_kinematics.hpp for each weight set h_i
};

// The generalized forces (mesh/mode_kinematics.hpp)
//   Q_i = Σ_f [ δG_f · h_i(f) + Ḡ_f · H_i(f) ] / (q∞ S_ref c_ref),  G_f = F_f − p∞ S_f,
// δG_f the tangent of the gauge face load along the direction (it includes
// −p∞ δS_f of the moving normals). `mode_weights[i]` holds h_i at each wall
// face (D values per face, order of surface_pressure); `second_variation`,
// if given, H_i = ∂²x/∂ξ_i∂ξ_j of the mode j that the direction is, at the
// same faces: the mean load's work along the change of the virtual
// displacement, in phase with the displacement (give it with δx, not δẋ).
template <int D>
LoadTangent<D> load_tangent(const Connectivity &conn, const Scheme<D> &s, const LoadAxes &axes,
                            const std::vector<double> &X, const std::vector<double> &q, const std::vector<double> *dq,
                            const std::vector<double> *dX, const std::vector<double> *dXdot,
                            const std::vector<std::vector<double>> &mode_weights, const double *dref = nullptr,
                            const std::vector<std::vector<double>> *second_variation = nullptr) {
  const std::vector<Dual> qd = make_dual(q, dq), Xd = make_dual(X, dX);
  const std::vector<double> zero(X.size(), 0.0);
  const std::vector<Dual> Xdot = make_dual(zero, dXdot);
  // the loads see the boundary faces only
  const Geometry<Dual> g = compute_geometry<Dual>(conn, Xd.data(), Xdot.data(), true);
  LoadTangent<D> t;
  LoadAxes a = axes;
  const Loads<Dual> L = integrate_loads<D, Dual>(conn, s, g, Xd.data(), qd.data(), a, dref);
  t.CL = tangent(L.CL);
  t.CD = tangent(L.CD);
  t.CM = tangent(L.CM);
  const auto sp = surface_pressure<D, Dual>(conn, s, g, X.data(), qd.data(), axes.q_inf);
  for (const auto &pt : sp) t.cp.push_back(tangent(pt.cp));
  if (mode_weights.empty()) return t;
  // gauge face loads Ḡ_f and their tangents δG_f, once for all modes
  const double p_inf = pressure<D>(s.q_inf, s.gas);
  std::vector<double> G(D * sp.size()), dG(D * sp.size());
  for (std::size_t k = 0; k < sp.size(); ++k) {
    const std::size_t fi = sp[k].face;
    const Vector<Dual, D> F = wall_force<D, Dual>(s, conn.faces[fi], g, fi, qd.data());
    for (int d = 0; d < D; ++d) {
      G[D * k + d] = value(F[d]) - p_inf * value(g.area[fi][d]);
      dG[D * k + d] = tangent(F[d]) - p_inf * tangent(g.area[fi][d]);
    }
  }
  const double qA = axes.q_inf * axes.ref_area * axes.ref_chord; // work per q∞ S_ref c_ref
  for (std::size_t i = 0; i < mode_weights.size(); ++i) {
    const std::vector<double> &h = mode_weights[i];
    const std::vector<double> *H = second_variation ? &(*second_variation)[i] : nullptr;
    if (h.size() != G.size() || (H && H->size() != G.size()))
      throw std::runtime_error("load_tangent: mode weights not at the wall faces of surface_pressure");
    double Q = 0.0;
    for (std::size_t e = 0; e < G.size(); ++e) Q += dG[e] * h[e] + (H ? G[e] * (*H)[e] : 0.0);
    t.generalized_force.push_back(Q / qA);
  }
  return t;
}

} // namespace sdeu
