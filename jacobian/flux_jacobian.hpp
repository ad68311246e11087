// Exact Jacobian blocks of the face fluxes, by forward-mode AD of the very
// kernel that makes the residual (physics/residual.hpp: MUSCL with the van
// Albada limiter and its derivative, Roe with the Harten–Yee correction,
// every boundary state). A face flux depends on its stencil (LL, L, R, RR);
// the reference is one AD pass with 4·NV derivatives for all four cells; the
// assembly takes the chain rule through the face state instead (Roe flux by
// AD with 2·NV derivatives, times the reconstruction's derivatives by hand),
// the same blocks to round-off at a fraction of the cost.
//
// R_L gets +F, R_R gets −F, so row L of ∂R/∂q gets +∂F/∂q_c and row R gets
// −∂F/∂q_c for every stencil cell c. The callback receives the blocks; the
// PETSc assembly (jacobian_assembly.cpp) and the matrix-free product used by
// the tests are two such callbacks.
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "jacobian/muscl_jacobian.hpp"
#include "jacobian/roe_jacobian.hpp"
#include "physics/residual.hpp"

namespace sdeu {

template <int D> struct FaceJacobian {
  static constexpr int NV = D + 2;
  using Block = Eigen::Matrix<double, NV, NV, Eigen::RowMajor>;
  std::array<int, 4> cell;  // LL, L, R, RR (kNoCell where absent)
  std::array<Block, 4> dF;  // ∂F/∂q of each stencil cell
  State<double, D> F;       // the flux itself
  // On the first-order stencil (L, R) at the face states (for_each_face_jacobian
  // only, not the full-AD reference): ∂F/∂q_left, ∂F/∂q_right of the Roe flux
  // (interior), ∂F/∂q_w (wall: LL lumped into L), ∂F/∂q_L (far field), zero
  // for R of a boundary face. The steady preconditioning matrix taken from
  // the exact matrix's pass (face_state_pc_blocks).
  std::array<Block, 2> dP;
};

// The blocks of dP as a face Jacobian of cells {L, R}, for the assembly.
template <int D> FaceJacobian<D> face_state_pc_blocks(const FaceJacobian<D> &J) {
  FaceJacobian<D> P;
  P.cell = {kNoCell, J.cell[1], J.cell[2], kNoCell};
  P.dF[1] = J.dP[0];
  P.dF[2] = J.dP[1];
  P.F = J.F;
  return P;
}

// One face by forward AD of the whole face kernel (face_flux), K·NV
// derivatives: the stencil slots first .. first+K−1 (0..3 = LL, L, R, RR)
// are seeded, the blocks of the others are zero. `outer`: the scheme sees LL
// and RR (MUSCL); passed as constants where they are not seeded.
template <int D, int K>
void face_jacobian_by_ad(const Face &f, const Scheme<D> &s, const Geometry<double> &g, std::size_t fi,
                         const double *q, double gamma, int first, bool outer, FaceJacobian<D> &J) {
  constexpr int NV = D + 2;
  using Deriv = Eigen::Matrix<double, K * NV, 1>;
  using AD = Eigen::AutoDiffScalar<Deriv>;
  State<AD, D> st[4];
  for (int k = 0; k < 4; ++k) {
    if (f.cell[k] == kNoCell) continue;
    const bool seeded = k >= first && k < first + K;
    for (int m = 0; m < NV; ++m)
      st[k][m] = seeded ? AD(q[NV * f.cell[k] + m], K * NV, (k - first) * NV + m) : AD(q[NV * f.cell[k] + m]);
  }
  const Point<AD> S{{AD(g.area[fi][0]), AD(g.area[fi][1]), AD(g.area[fi][2])}};
  const AD gf(g.grid_flux[fi]);
  const bool ll = outer && f.cell[0] != kNoCell, rr = outer && f.cell[3] != kNoCell;
  const State<AD, D> F = face_flux<D, AD>(s, f.boundary, ll ? &st[0] : nullptr, st[1],
                                          f.cell[2] != kNoCell ? &st[2] : nullptr, rr ? &st[3] : nullptr, S, gf,
                                          s.limiter_eps[fi], promote_state<D, AD>(far_stream<D, double>(s, fi, gamma)));
  for (int m = 0; m < NV; ++m) {
    J.F[m] = F[m].value();
    const Deriv &d = F[m].derivatives();
    const bool empty = d.size() == 0; // a flux component independent of q
    for (int k = 0; k < 4; ++k)
      for (int n = 0; n < NV; ++n)
        J.dF[k](m, n) = (empty || k < first || k >= first + K) ? 0.0 : d[(k - first) * NV + n];
  }
}

// The stencil cells a face's blocks refer to: NC = 4 (MUSCL) all four, NC = 2
// (first order) L and R only.
template <int D, int NC> void set_face_cells(const Face &f, FaceJacobian<D> &J) {
  J.cell = f.cell;
  if (NC == 2) J.cell[0] = J.cell[3] = kNoCell;
}

// The reference: one AD pass per face through the whole face kernel, 4·NV
// derivatives (NC = 4) or 2·NV (NC = 2, the first-order flux does not see LL
// and RR). Kept for the tests and the bench, which hold the chain rule
// below against it.
template <int D, int NC, class Visit>
void for_each_face_jacobian_full_ad_nc(const Connectivity &conn, const Scheme<D> &s, const Geometry<double> &g,
                                       const double *q, Visit &&visit) {
  FaceJacobian<D> J;
  // Γ of the far-field vortex held at its value: these blocks are ∂F/∂q at
  // fixed Γ, the coupling through Γ is the rank-one term of vortex_coupling.hpp
  const double gamma = circulation<D, double>(conn, s, g, q);
  for (std::size_t fi = 0; fi < conn.faces.size(); ++fi) {
    const Face &f = conn.faces[fi];
    set_face_cells<D, NC>(f, J);
    face_jacobian_by_ad<D, NC>(f, s, g, fi, q, gamma, NC == 4 ? 0 : 1, NC == 4, J);
    visit(fi, J);
  }
}

// An interior face by the chain rule: F = |S| F_Roe(q_left, q_right), the
// face states of the reconstruction (muscl_jacobian.hpp),
//
//   ∂F/∂q_LL = A_l ∂q_left/∂q_LL,                ∂F/∂q_RR = A_r ∂q_right/∂q_RR,
//   ∂F/∂q_L  = A_l ∂q_left/∂q_L + A_r ∂q_right/∂q_L,   likewise q_R,
//
// with A_l, A_r = ∂F/∂(q_left, q_right) of the Roe flux, by hand
// (roe_jacobian.hpp; the assembly) or by one AD pass with 2·NV derivatives
// (RoeBlocks::ByAd, the tests' and the bench's reference, which also takes
// the wall and symmetry faces by AD); the reconstruction, whose derivatives
// are block diagonal, stays out of either.
enum class RoeBlocks { ByHand, ByAd };

template <int D, int NC>
void interior_face_jacobian(const Face &f, const Scheme<D> &s, const Geometry<double> &g, std::size_t fi,
                            const double *q, FaceJacobian<D> &J, RoeBlocks roe = RoeBlocks::ByHand) {
  constexpr int NV = D + 2;
  using Deriv = Eigen::Matrix<double, 2 * NV, 1>;
  using AD = Eigen::AutoDiffScalar<Deriv>;
  const bool ll = NC == 4 && f.cell[0] != kNoCell, rr = NC == 4 && f.cell[3] != kNoCell;
  const State<double, D> qL = load_state<D>(q, f.cell[1]), qR = load_state<D>(q, f.cell[2]);
  State<double, D> qLL, qRR, q_left, q_right;
  if (ll) qLL = load_state<D>(q, f.cell[0]);
  if (rr) qRR = load_state<D>(q, f.cell[3]);
  const State<double, D> &eps = s.limiter_eps[fi];
  q_left = ll ? muscl_face_state<D>(qLL, qL, qR, s.muscl, eps) : muscl_face_state_one_sided<D>(qL, qR, s.muscl);
  q_right = rr ? muscl_face_state<D>(qRR, qR, qL, s.muscl, eps) : muscl_face_state_one_sided<D>(qR, qL, s.muscl);
  const MusclJacobian<D> left = ll ? muscl_face_state_jacobian<D>(qLL, qL, qR, s.muscl, eps)
                                   : muscl_face_state_one_sided_jacobian<D>(s.muscl);
  const MusclJacobian<D> right = rr ? muscl_face_state_jacobian<D>(qRR, qR, qL, s.muscl, eps)
                                    : muscl_face_state_one_sided_jacobian<D>(s.muscl);

  const FaceFrame<D, double> fr = face_frame<D, double>(g.area[fi], g.grid_flux[fi]);
  VariableBlock<D> Al, Ar;
  if (roe == RoeBlocks::ByHand) {
    const RoeJacobian<D> rj = roe_flux_jacobian<D>(q_left, q_right, fr.n, fr.v_n, s.gas, s.roe);
    for (int m = 0; m < NV; ++m) J.F[m] = rj.F[m] * fr.area;
    Al = rj.dL * fr.area;
    Ar = rj.dR * fr.area;
  } else {
    State<AD, D> a, b;
    for (int m = 0; m < NV; ++m) a[m] = AD(q_left[m], 2 * NV, m), b[m] = AD(q_right[m], 2 * NV, NV + m);
    const State<AD, D> F = roe_flux<D>(a, b, fr.n, fr.v_n, s.gas, s.roe); // n, v_n plain numbers
    for (int m = 0; m < NV; ++m) {
      J.F[m] = F[m].value() * fr.area;
      const Deriv &d = F[m].derivatives();
      for (int k = 0; k < NV; ++k) Al(m, k) = d[k] * fr.area, Ar(m, k) = d[NV + k] * fr.area;
    }
  }
  J.dP[0] = Al;
  J.dP[1] = Ar;
  using M = MusclJacobian<D>;
  if (ll) left.right_multiply(Al, M::kBehind, J.dF[0], false);
  else J.dF[0].setZero();
  left.right_multiply(Al, M::kSelf, J.dF[1], false);
  right.right_multiply(Ar, M::kAcross, J.dF[1], true);
  left.right_multiply(Al, M::kAcross, J.dF[2], false);
  right.right_multiply(Ar, M::kSelf, J.dF[2], true);
  if (rr) right.right_multiply(Ar, M::kBehind, J.dF[3], false);
  else J.dF[3].setZero();
}

// A wall or symmetry face by the chain rule: F = |S| F_Roe(q_w, M(q_w)),
// q_w = 1.5 q_L − 0.5 q_LL on a MUSCL wall with a second cell, q_L
// otherwise (wall_face_state), M the slip-wall mirror (slip_wall_state:
// u → u − 2Un, ρ and p kept), linear in q:
//
//   ρ' = ρ,   m' = m − 2(m·n − ρv_n) n,   E' = E − 2v_n(m·n − ρv_n),
//
// so ∂F/∂q_w = |S| (A_l + A_r ∂M/∂q), times 1.5 and −0.5 for L and LL.
template <int D, int NC>
void slip_face_jacobian(const Face &f, const Scheme<D> &s, const Geometry<double> &g, std::size_t fi, const double *q,
                        FaceJacobian<D> &J) {
  constexpr int NV = D + 2, E = D + 1;
  const bool ll = NC == 4 && f.boundary == int(BoundaryKind::Wall) && f.cell[0] != kNoCell;
  const State<double, D> qL = load_state<D>(q, f.cell[1]);
  State<double, D> qLL;
  if (ll) qLL = load_state<D>(q, f.cell[0]);
  const FaceFrame<D, double> fr = face_frame<D, double>(g.area[fi], g.grid_flux[fi]);
  const State<double, D> q_w = f.boundary == int(BoundaryKind::Wall) ? wall_face_state<D>(ll ? &qLL : nullptr, qL, s.muscl) : qL;
  const State<double, D> q_m = slip_wall_state<D>(q_w, fr.n, fr.v_n, s.gas);
  const RoeJacobian<D> rj = roe_flux_jacobian<D>(q_w, q_m, fr.n, fr.v_n, s.gas, s.roe);
  VariableBlock<D> M = VariableBlock<D>::Identity();
  for (int d = 0; d < D; ++d) {
    M(1 + d, 0) = 2.0 * fr.v_n * fr.n[d];
    for (int k = 0; k < D; ++k) M(1 + d, 1 + k) -= 2.0 * fr.n[d] * fr.n[k];
    M(E, 1 + d) = -2.0 * fr.v_n * fr.n[d];
  }
  M(E, 0) = 2.0 * fr.v_n * fr.v_n;
  const VariableBlock<D> B = fr.area * (rj.dL + rj.dR * M);
  for (int m = 0; m < NV; ++m) J.F[m] = rj.F[m] * fr.area;
  const bool muscl_wall = ll && s.muscl.order != Reconstruction::FirstOrder;
  if (muscl_wall) J.dF[0] = -0.5 * B, J.dF[1] = 1.5 * B;
  else J.dF[0].setZero(), J.dF[1] = B;
  J.dF[2].setZero();
  J.dF[3].setZero();
}

// The face blocks, the same as the reference above to round-off: interior
// faces by the chain rule, wall and symmetry faces by the chain rule through
// the mirror state, far-field faces (the characteristic state; few) by AD of
// the whole face kernel, seeding only the cell their flux sees (L).
template <int D, int NC, class Visit>
void for_each_face_jacobian_nc(const Connectivity &conn, const Scheme<D> &s, const Geometry<double> &g, const double *q,
                               Visit &&visit, RoeBlocks roe = RoeBlocks::ByHand) {
  FaceJacobian<D> J;
  const double gamma = circulation<D, double>(conn, s, g, q); // Γ held fixed, as above
  for (std::size_t fi = 0; fi < conn.faces.size(); ++fi) {
    const Face &f = conn.faces[fi];
    set_face_cells<D, NC>(f, J);
    if (f.cell[2] != kNoCell) interior_face_jacobian<D, NC>(f, s, g, fi, q, J, roe);
    else if (f.boundary != int(BoundaryKind::FarField) && roe == RoeBlocks::ByHand) slip_face_jacobian<D, NC>(f, s, g, fi, q, J);
    else if (NC == 4 && f.boundary == int(BoundaryKind::Wall) && f.cell[0] != kNoCell)
      face_jacobian_by_ad<D, 2>(f, s, g, fi, q, gamma, 0, true, J);
    else face_jacobian_by_ad<D, 1>(f, s, g, fi, q, gamma, 1, NC == 4, J);
    if (f.cell[2] == kNoCell) J.dP[0] = J.dF[0] + J.dF[1], J.dP[1].setZero();
    visit(fi, J);
  }
}

template <int D, class Visit>
void for_each_face_jacobian(const Connectivity &conn, const Scheme<D> &s, const Geometry<double> &g, const double *q,
                            Visit &&visit, RoeBlocks roe = RoeBlocks::ByHand) {
  if (s.muscl.order == Reconstruction::FirstOrder) for_each_face_jacobian_nc<D, 2>(conn, s, g, q, visit, roe);
  else for_each_face_jacobian_nc<D, 4>(conn, s, g, q, visit, roe);
}

template <int D, class Visit>
void for_each_face_jacobian_full_ad(const Connectivity &conn, const Scheme<D> &s, const Geometry<double> &g,
                                    const double *q, Visit &&visit) {
  if (s.muscl.order == Reconstruction::FirstOrder) for_each_face_jacobian_full_ad_nc<D, 2>(conn, s, g, q, visit);
  else for_each_face_jacobian_full_ad_nc<D, 4>(conn, s, g, q, visit);
}

// Adds a face's blocks into a block matrix whose NV×NV blocks are stored
// column by column (the block CSR of jacobian_csr.hpp, PETSc's BAIJ): row L
// gets +∂F/∂q_c, row R −∂F/∂q_c. `block(r, c)` points at coupling (r, c),
// or is null to skip it.
template <int D, class Block> void add_face_blocks(const FaceJacobian<D> &J, Block &&block) {
  constexpr int NV = D + 2;
  for (int side = 1; side <= 2; ++side) {
    const int r = J.cell[side];
    if (r == kNoCell) continue;
    const double sign = side == 1 ? 1.0 : -1.0;
    for (int k = 0; k < 4; ++k) {
      if (J.cell[k] == kNoCell) continue;
      auto *b = block(r, J.cell[k]);
      if (!b) continue;
      for (int m = 0; m < NV; ++m)
        for (int n = 0; n < NV; ++n) b[n * NV + m] += sign * J.dF[k](m, n);
    }
  }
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
