// The exact Jacobian's far-field vortex term. With the point-vortex far
// field (physics/farfield_vortex.hpp) the residual is R(q, Γ(q)): the face
// blocks of flux_jacobian.hpp are ∂R/∂q at fixed Γ, and the rest is
//
//   ∂R/∂q = (∂R/∂q)_Γ + u wᵀ,   u = ∂R/∂Γ (far-field cells), w = ∂Γ/∂q (wall cells),
//
// a dense but rank-one coupling of every far-field cell to every wall cell.
// It is applied in the operator's product (never stored in the sparse
// matrix, whose factorization preconditions it): one dot product and one
// axpy per product. Both vectors by forward AD of the same face kernels.
//
// Grid motion moves Γ too (the wall normals and velocities): motion_sources
// (motion_sensitivity.hpp) takes ∂Γ/∂x·x̃ and ∂Γ/∂ẋ·x̃ from the wall faces'
// ∂F/∂(S, g) it already has, and the motion source gains u·(∂Γ/∂x·x̃ + iω ∂Γ/∂ẋ·x̃).
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "physics/residual.hpp"

namespace sdeu {

struct RankOneTerm {
  std::vector<double> u, w; // the term u wᵀ; both empty when there is none
  bool empty() const { return u.empty(); }
};

template <int D>
RankOneTerm vortex_coupling(const Connectivity &conn, const Scheme<D> &s, const Geometry<double> &g, const double *q) {
  constexpr int NV = D + 2;
  RankOneTerm t;
  if (!s.vortex.on) return t;
  t.u.assign(conn.cells * NV, 0.0);
  t.w.assign(conn.cells * NV, 0.0);
  const double gamma = circulation<D, double>(conn, s, g, q);
  // u: the far-field faces' fluxes with Γ as the one AD direction
  using AD1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  const AD1 gamma_ad(gamma, 1, 0);
  for (std::size_t fi = conn.interior_faces; fi < conn.faces.size(); ++fi) {
    const Face &f = conn.faces[fi];
    if (f.boundary != int(BoundaryKind::FarField)) continue;
    const State<double, D> qL = load_state<D>(q, f.cell[1]);
    const Point<AD1> S{{AD1(g.area[fi][0]), AD1(g.area[fi][1]), AD1(g.area[fi][2])}};
    const State<AD1, D> F = face_flux<D, AD1, double>(s, f.boundary, nullptr, qL, nullptr, nullptr, S,
                                                      AD1(g.grid_flux[fi]), s.limiter_eps[fi],
                                                      far_stream<D, AD1>(s, fi, gamma_ad));
    for (int m = 0; m < NV; ++m)
      t.u[NV * f.cell[1] + m] += F[m].derivatives().size() ? F[m].derivatives()[0] : 0.0;
  }
  // w: Γ's wall sum with the wall faces' stencil cells (LL, L) as directions
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 2 * NV, 1>>;
  for (std::size_t fi = conn.interior_faces; fi < conn.faces.size(); ++fi) {
    const Face &f = conn.faces[fi];
    if (f.boundary != int(BoundaryKind::Wall)) continue;
    State<AD, D> st[2];
    for (int k = 0; k < 2; ++k) {
      if (f.cell[k] == kNoCell) continue;
      for (int m = 0; m < NV; ++m) st[k][m] = AD(q[NV * f.cell[k] + m], 2 * NV, k * NV + m);
    }
    const Point<AD> S{{AD(g.area[fi][0]), AD(g.area[fi][1]), AD(g.area[fi][2])}};
    const AD dgamma = wall_circulation<D, AD>(s, S, AD(g.grid_flux[fi]), s.limiter_eps[fi],
                                              f.cell[0] != kNoCell ? &st[0] : nullptr, st[1]);
    if (dgamma.derivatives().size() == 0) continue;
    for (int k = 0; k < 2; ++k)
      if (f.cell[k] != kNoCell)
        for (int m = 0; m < NV; ++m) t.w[NV * f.cell[k] + m] += dgamma.derivatives()[k * NV + m];
  }
  return t;
}

} // namespace sdeu
