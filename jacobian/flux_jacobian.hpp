// Exact Jacobian blocks of the face fluxes, by forward-mode AD of the very
// kernel that makes the residual (physics/residual.hpp: MUSCL with the van
// Albada limiter and its derivative, Roe with the Harten–Yee correction,
// every boundary state). A face flux depends on its stencil (LL, L, R, RR);
// one AD pass with 4·NV derivatives gives ∂F/∂q for all four cells.
//
// R_L gets +F, R_R gets −F, so row L of ∂R/∂q gets +∂F/∂q_c and row R gets
// −∂F/∂q_c for every stencil cell c. The callback receives the blocks; the
// PETSc assembly (jacobian_assembly.cpp) and the matrix-free product used by
// the tests are two such callbacks.
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "physics/residual.hpp"

namespace sdeu {

template <int D> struct FaceJacobian {
  static constexpr int NV = D + 2;
  using Block = Eigen::Matrix<double, NV, NV, Eigen::RowMajor>;
  std::array<int, 4> cell;  // LL, L, R, RR (kNoCell where absent)
  std::array<Block, 4> dF;  // ∂F/∂q of each stencil cell
  State<double, D> F;       // the flux itself
};

// One AD pass per face. NC = 4 stencil cells for MUSCL; NC = 2 (L, R) for the
// first-order scheme, whose flux does not see LL and RR: half the derivatives.
template <int D, int NC, class Visit>
void for_each_face_jacobian_nc(const Connectivity &conn, const Scheme<D> &s, const Geometry<double> &g, const double *q,
                               Visit &&visit) {
  constexpr int NV = D + 2;
  constexpr int first = NC == 4 ? 0 : 1; // stencil slots 0..3 = LL, L, R, RR
  using Deriv = Eigen::Matrix<double, NC * NV, 1>;
  using AD = Eigen::AutoDiffScalar<Deriv>;
  FaceJacobian<D> J;
  // Γ of the far-field vortex held at its value: these blocks are ∂F/∂q at
  // fixed Γ, the coupling through Γ is the rank-one term of vortex_coupling.hpp
  const double gamma = circulation<D, double>(conn, s, g, q);
  for (std::size_t fi = 0; fi < conn.faces.size(); ++fi) {
    const Face &f = conn.faces[fi];
    State<AD, D> st[4];
    for (int k = first; k < first + NC; ++k) {
      if (f.cell[k] == kNoCell) continue;
      for (int m = 0; m < NV; ++m) st[k][m] = AD(q[NV * f.cell[k] + m], NC * NV, (k - first) * NV + m);
    }
    const Point<AD> S{{AD(g.area[fi][0]), AD(g.area[fi][1]), AD(g.area[fi][2])}};
    const AD gf(g.grid_flux[fi]);
    const bool ll = NC == 4 && f.cell[0] != kNoCell, rr = NC == 4 && f.cell[3] != kNoCell;
    const State<AD, D> F = face_flux<D, AD>(s, f.boundary, ll ? &st[0] : nullptr, st[1],
                                            f.cell[2] != kNoCell ? &st[2] : nullptr, rr ? &st[3] : nullptr, S, gf,
                                            s.limiter_eps[fi], promote_state<D, AD>(far_stream<D, double>(s, fi, gamma)));
    J.cell = f.cell;
    if (NC == 2) J.cell[0] = J.cell[3] = kNoCell;
    for (int m = 0; m < NV; ++m) {
      J.F[m] = F[m].value();
      const Deriv &d = F[m].derivatives();
      const bool empty = d.size() == 0; // a flux component independent of q
      for (int k = 0; k < 4; ++k)
        for (int n = 0; n < NV; ++n)
          J.dF[k](m, n) = (empty || k < first || k >= first + NC) ? 0.0 : d[(k - first) * NV + n];
    }
    visit(fi, J);
  }
}

template <int D, class Visit>
void for_each_face_jacobian(const Connectivity &conn, const Scheme<D> &s, const Geometry<double> &g, const double *q,
                            Visit &&visit) {
  if (s.muscl.order == Reconstruction::FirstOrder) for_each_face_jacobian_nc<D, 2>(conn, s, g, q, visit);
  else for_each_face_jacobian_nc<D, 4>(conn, s, g, q, visit);
}

// y = (∂R/∂q) v, matrix-free from the face blocks (for tests and checks).
template <int D>
std::vector<double> jacobian_times(const Connectivity &conn, const Scheme<D> &s, const Geometry<double> &g,
                                   const double *q, const double *v) {
  constexpr int NV = D + 2;
  std::vector<double> y(conn.cells * NV, 0.0);
  for_each_face_jacobian<D>(conn, s, g, q, [&](std::size_t, const FaceJacobian<D> &J) {
    for (int k = 0; k < 4; ++k) {
      if (J.cell[k] == kNoCell) continue;
      const Eigen::Map<const Eigen::Matrix<double, NV, 1>> vk(v + NV * J.cell[k]);
      const Eigen::Matrix<double, NV, 1> dFv = J.dF[k] * vk;
      for (int m = 0; m < NV; ++m) {
        y[NV * J.cell[1] + m] += dFv[m];
        if (J.cell[2] != kNoCell) y[NV * J.cell[2] + m] -= dFv[m];
      }
    }
  });
  return y;
}

} // namespace sdeu
