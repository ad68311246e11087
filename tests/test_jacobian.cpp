// The exact Jacobian ∂R/∂q (AD of the face kernel) against complex step and
// central finite differences of the residual, on rough transonic and
// supersonic states where the van Albada limiter is active, for every
// boundary kind (slip wall, subsonic and supersonic far field, the far-field
// point vortex), on a moving grid and on the 3D path: a one-layer extrusion
// and a genuinely 3D wing grid (warped, twisted multi-layer C-grid: wall,
// wake cut, far field, symmetry planes at both ends, no planar face).
#include <gtest/gtest.h>

#include <complex>
#include <random>

#include "grids_for_tests.hpp"
#include "jacobian/flux_jacobian.hpp"
#include "jacobian/jacobian_csr.hpp"
#include "jacobian/vortex_coupling.hpp"
#include "physics/flow_conditions.hpp"

using namespace sdeu;
using cplx = std::complex<double>;

namespace {

template <int D> struct Case {
  Grid grid;
  Connectivity conn;
  std::vector<double> X, Xdot, q;
  Scheme<D> s;
};

// Free stream at Mach M plus a rough perturbation (a jump and noise) so that
// limiter, entropy fix and every boundary branch see non-trivial states.
template <int D> Case<D> make_case(const Grid &grid, double mach, bool moving, unsigned seed) {
  Case<D> c;
  c.grid = grid;
  c.conn = build_connectivity(grid);
  c.X = gather_coordinates(grid);
  c.Xdot.assign(c.X.size(), 0.0);
  if (moving)
    for (std::size_t n = 0; n < c.conn.nodes; ++n) {
      c.Xdot[3 * n] = 0.05 * std::sin(c.X[3 * n + 1]);
      c.Xdot[3 * n + 1] = -0.1 + 0.03 * c.X[3 * n];
      if (D == 3) c.Xdot[3 * n + 2] = 0.04 * std::cos(c.X[3 * n] + c.X[3 * n + 1]);
    }
  c.s.q_inf = D == 2 ? free_stream_state<D>(mach, 0.05, 0.0, c.s.gas) : free_stream_state<D>(mach, 0.0, 0.05, c.s.gas);
  set_limiter_scale<D>(c.s, c.conn, c.X, 1.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  c.q.resize(c.conn.cells * (D + 2));
  for (std::size_t i = 0; i < c.conn.cells; ++i) {
    const auto p = cell_centroid(c.conn, i, c.X.data());
    Primitive<double, D> w = to_primitive<D>(c.s.q_inf, c.s.gas);
    const double jump = p[0] > 0.3 ? 1.3 : 1.0;
    w.rho *= jump * (1 + 0.05 * noise(rng));
    w.p *= jump * jump * (1 + 0.05 * noise(rng));
    for (int d = 0; d < D; ++d) w.u[d] += 0.08 * noise(rng);
    const auto qc = to_conserved<D>(w, c.s.gas);
    for (int m = 0; m < D + 2; ++m) c.q[(D + 2) * i + m] = qc[m];
  }
  return c;
}

template <int D> std::vector<cplx> complex_residual(const Case<D> &c, const std::vector<cplx> &q) {
  std::vector<cplx> Xc(c.X.begin(), c.X.end()), Xdc(c.Xdot.begin(), c.Xdot.end());
  const auto g = compute_geometry<cplx>(c.conn, Xc.data(), Xdc.data());
  std::vector<cplx> R(q.size());
  residual<D, cplx>(c.conn, c.s, g, q.data(), R.data());
  return R;
}

template <int D> void check_jacobian(const Case<D> &c, double tol_cs, double tol_fd) {
  const auto g = compute_geometry(c.conn, c.X.data(), c.Xdot.data());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(c.q.size());
  for (auto &x : v) x = u(rng);
  std::vector<double> Jv = jacobian_times<D>(c.conn, c.s, g, c.q.data(), v.data());
  // the far-field vortex's rank-one term u (wᵀv), which the face blocks leave out
  const RankOneTerm r1 = vortex_coupling<D>(c.conn, c.s, g, c.q.data());
  const std::vector<double> Jv_sparse = Jv;
  if (!r1.empty()) {
    double wv = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) wv += r1.w[i] * v[i];
    for (std::size_t i = 0; i < v.size(); ++i) Jv[i] += r1.u[i] * wv;
  }

  // complex step: Im R(q + i h v)/h, exact to round-off for h = 1e-30
  const double h = 1e-30;
  std::vector<cplx> qc(c.q.size());
  for (std::size_t i = 0; i < qc.size(); ++i) qc[i] = cplx(c.q[i], h * v[i]);
  const auto Rc = complex_residual<D>(c, qc);
  // central finite difference
  const double e = 1e-6;
  std::vector<double> qp(c.q), qm(c.q), Rp(c.q.size()), Rm(c.q.size());
  for (std::size_t i = 0; i < qp.size(); ++i) qp[i] += e * v[i], qm[i] -= e * v[i];
  residual<D>(c.conn, c.s, g, qp.data(), Rp.data());
  residual<D>(c.conn, c.s, g, qm.data(), Rm.data());

  double n_cs = 0, n_fd = 0, n_ref = 0, n_sparse = 0;
  for (std::size_t i = 0; i < Jv.size(); ++i) {
    const double cs = Rc[i].imag() / h, fd = (Rp[i] - Rm[i]) / (2 * e);
    n_cs += std::pow(Jv[i] - cs, 2);
    n_fd += std::pow(Jv[i] - fd, 2);
    n_sparse += std::pow(Jv_sparse[i] - cs, 2);
    n_ref += cs * cs;
  }
  const double err_cs = std::sqrt(n_cs / n_ref), err_fd = std::sqrt(n_fd / n_ref);
  std::printf("  |Jv - CS|/|CS| = %.2e, |Jv - FD|/|CS| = %.2e\n", err_cs, err_fd);
  EXPECT_LT(err_cs, tol_cs);
  EXPECT_LT(err_fd, tol_fd);
  if (!r1.empty()) { // the rank-one term matters: the face blocks alone miss it by far more
    std::printf("  without the rank-one term: |Jv - CS|/|CS| = %.2e\n", std::sqrt(n_sparse / n_ref));
    EXPECT_GT(std::sqrt(n_sparse / n_ref), 1e3 * tol_cs);
  }
}

// The block-CSR assembly (the frequency-domain operator and preconditioning
// matrix) against the matrix-free product of the same face blocks checked
// above; the first-order pattern holds only the L, R couplings.
template <int D> void check_csr(const Case<D> &c) {
  constexpr int NV = D + 2;
  const auto g = compute_geometry(c.conn, c.X.data(), c.Xdot.data());
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(c.q.size());
  for (auto &x : v) x = u(rng);
  const bool first = c.s.muscl.order == Reconstruction::FirstOrder;
  BlockCsr J = flow_matrix_pattern(c.conn, NV, first);
  assemble_flow_jacobian<D>(c.conn, c.s, g, c.q.data(), J);
  const std::vector<double> ref = jacobian_times<D>(c.conn, c.s, g, c.q.data(), v.data());
  double n_err = 0, n_ref = 0;
  for (std::size_t r = 0; r < J.rows(); ++r)
    for (int m = 0; m < NV; ++m) {
      double y = 0.0;
      for (int k = J.row[r]; k < J.row[r + 1]; ++k)
        for (int n = 0; n < NV; ++n) y += J.entry(k, m, n) * v[NV * J.col[k] + n];
      n_err += std::pow(y - ref[NV * r + m], 2);
      n_ref += std::pow(ref[NV * r + m], 2);
    }
  EXPECT_LT(std::sqrt(n_err / n_ref), 1e-14);
  // couplings per row: itself and its 2D face neighbours (first order), or
  // also the next-but-one cells along each grid line (MUSCL)
  const int most = first ? 1 + 2 * D : 1 + 4 * D;
  for (std::size_t r = 0; r < J.rows(); ++r) {
    EXPECT_LE(J.row[r + 1] - J.row[r], most);
    EXPECT_GE(J.find(int(r), int(r)), 0);
  }
}

Grid box_with_wall(int n) {
  Grid g = test_grids::curved_box(n, 2.0, 0.15);
  g.patches[0].kind = BoundaryKind::Wall; // j-min a slip wall, the rest far field
  return g;
}

} // namespace

// Tolerances: complex step has no subtractive cancellation, so AD and CS
// agree to round-off (1e-12 leaves room for the sum over cells); central
// differences carry O(e²) truncation and O(ε/e) round-off, 1e-7 relative.
TEST(Jacobian, TransonicWithWallAndSubsonicFarField) {
  check_jacobian<2>(make_case<2>(box_with_wall(12), 0.8, false, 1), 1e-12, 1e-7);
}
// The far-field point vortex: Γ from the wall fluxes couples every far-field
// cell to the wall cells (the rank-one term of vortex_coupling.hpp), on a
// fixed and on a moving grid.
TEST(Jacobian, FarFieldVortex) {
  for (bool moving : {false, true}) {
    auto c = make_case<2>(box_with_wall(12), 0.7, moving, 12);
    FlowSpec f;
    f.mach = 0.7;
    f.alpha_deg = 0.05 * 180.0 / M_PI; // make_case's free-stream angle
    set_farfield_vortex<2>(c.s, c.conn, c.X, f);
    check_jacobian<2>(c, 1e-12, 1e-7);
  }
}
TEST(Jacobian, SupersonicFarField) { check_jacobian<2>(make_case<2>(box_with_wall(12), 1.4, false, 2), 1e-12, 1e-7); }
TEST(Jacobian, MovingGrid) { check_jacobian<2>(make_case<2>(box_with_wall(12), 0.7, true, 3), 1e-12, 1e-7); }
TEST(Jacobian, FirstOrder) {
  auto c = make_case<2>(box_with_wall(10), 0.8, false, 4);
  c.s.muscl.order = Reconstruction::FirstOrder;
  check_jacobian<2>(c, 1e-12, 1e-7);
}
TEST(Jacobian, ThreeD) {
  check_jacobian<3>(make_case<3>(test_grids::extrude(box_with_wall(8), 0.5), 0.8, false, 5), 1e-12, 1e-7);
}
// The warped 3D wing grid has what the checks below rely on: every boundary
// kind, a wake cut (interior faces with the wall's j-line), and faces that
// are far from planar (|det(x1 − x0, x2 − x0, x3 − x0)| against the cube of
// the face's size).
TEST(Jacobian, WarpedWingGridIsGenuinelyThreeD) {
  const Grid g = test_grids::warped_c_wing();
  const Connectivity conn = build_connectivity(g);
  const std::vector<double> X = gather_coordinates(g);
  int kinds[3] = {0, 0, 0}, warped = 0;
  for (const Face &f : conn.faces) {
    if (f.cell[2] == kNoCell) ++kinds[f.boundary];
    double e[3][3], size = 0.0;
    for (int a = 0; a < 3; ++a)
      for (int d = 0; d < 3; ++d) e[a][d] = X[3 * f.node[a + 1] + d] - X[3 * f.node[0] + d];
    for (int a = 0; a < 3; ++a) size = std::max(size, std::sqrt(e[a][0] * e[a][0] + e[a][1] * e[a][1] + e[a][2] * e[a][2]));
    const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) - e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                       e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    warped += std::abs(det) > 1e-4 * size * size * size;
  }
  EXPECT_GT(kinds[int(BoundaryKind::Wall)], 0);
  EXPECT_GT(kinds[int(BoundaryKind::FarField)], 0);
  EXPECT_EQ(kinds[int(BoundaryKind::Symmetry)], 2 * 28 * 6); // both span ends, whole C-slice
  EXPECT_GT(warped, int(0.9 * conn.faces.size()));
  // the wake cut was found: the C-grid's j-min faces off the airfoil are interior
  const std::size_t boundary = conn.faces.size() - conn.interior_faces;
  EXPECT_EQ(boundary, std::size_t(2 * 28 * 6 + 3 * (28 - 8) + 3 * (28 + 2 * 6)));
  for (std::size_t c = 0; c < conn.cells; ++c) EXPECT_GT(cell_volume(conn, c, X.data()), 0.0) << "cell " << c;
}

TEST(Jacobian, ThreeDWarpedWing) {
  const Grid g = test_grids::warped_c_wing();
  check_jacobian<3>(make_case<3>(g, 0.8, false, 31), 1e-12, 1e-7);
  check_jacobian<3>(make_case<3>(g, 0.7, true, 32), 1e-12, 1e-7);
  check_jacobian<3>(make_case<3>(g, 1.4, false, 33), 1e-12, 1e-7);
  check_jacobian<3>(make_case<3>(g, 1.4, true, 34), 1e-12, 1e-7);
  auto first = make_case<3>(g, 0.8, true, 35);
  first.s.muscl.order = Reconstruction::FirstOrder;
  check_jacobian<3>(first, 1e-12, 1e-7);
}

TEST(JacobianCsr, MatchesTheMatrixFreeProduct) {
  check_csr<2>(make_case<2>(box_with_wall(12), 0.8, true, 6));
  auto c = make_case<2>(box_with_wall(10), 0.8, false, 7);
  c.s.muscl.order = Reconstruction::FirstOrder;
  check_csr<2>(c);
  check_csr<3>(make_case<3>(test_grids::extrude(box_with_wall(8), 0.5), 0.8, false, 8));
  check_csr<3>(make_case<3>(test_grids::warped_c_wing(), 0.8, true, 36));
  auto first = make_case<3>(test_grids::warped_c_wing(), 0.8, false, 37);
  first.s.muscl.order = Reconstruction::FirstOrder;
  check_csr<3>(first);
}

// The exact Jacobian compressed onto the compact stencil (the preconditioning
// matrix of -lfd_jacobian compact): the compact pattern; every block row keeps
// its sum; each next-but-one coupling lands on the face neighbour in between
// (none on the diagonal, also across a block interface); and a Jacobian
// without such couplings (first order) comes back unchanged.
template <int D> void check_compact(const Case<D> &c) {
  constexpr int NV = D + 2, NB = NV * NV;
  const auto g = compute_geometry(c.conn, c.X.data(), c.Xdot.data());
  BlockCsr J = flow_matrix_pattern(c.conn, NV);
  assemble_flow_jacobian<D>(c.conn, c.s, g, c.q.data(), J);
  const BlockCsr pattern = flow_matrix_pattern(c.conn, NV, true);
  const BlockCsr P = compact_jacobian(J, pattern);
  ASSERT_EQ(P.col, pattern.col);
  double scale = 0.0;
  for (double a : J.val) scale = std::max(scale, std::abs(a));
  int lumped = 0;
  for (std::size_t r = 0; r < J.rows(); ++r) {
    double sum_j[NB] = {}, sum_p[NB] = {};
    for (int k = J.row[r]; k < J.row[r + 1]; ++k) {
      for (int e = 0; e < NB; ++e) sum_j[e] += J.block(k)[e];
      lumped += P.find(int(r), J.col[k]) < 0;
    }
    for (int k = P.row[r]; k < P.row[r + 1]; ++k)
      for (int e = 0; e < NB; ++e) sum_p[e] += P.block(k)[e];
    for (int e = 0; e < NB; ++e) ASSERT_NEAR(sum_p[e], sum_j[e], 1e-13 * scale) << "row " << r;
    const double *pd = P.block(P.find(int(r), int(r))), *jd = J.block(J.find(int(r), int(r)));
    for (int e = 0; e < NB; ++e) ASSERT_EQ(pd[e], jd[e]) << "row " << r << ": a coupling went to the diagonal";
  }
  EXPECT_GT(lumped, int(J.rows())); // MUSCL: most rows have next-but-one couplings

  auto first = c.s;
  first.muscl.order = Reconstruction::FirstOrder;
  BlockCsr J1full = flow_matrix_pattern(c.conn, NV), J1 = pattern;
  assemble_flow_jacobian<D>(c.conn, first, g, c.q.data(), J1full);
  assemble_flow_jacobian<D>(c.conn, first, g, c.q.data(), J1);
  const BlockCsr P1 = compact_jacobian(J1full, pattern);
  ASSERT_EQ(P1.val.size(), J1.val.size());
  for (std::size_t e = 0; e < J1.val.size(); ++e) ASSERT_NEAR(P1.val[e], J1.val[e], 1e-15 * scale);
}

TEST(JacobianCsr, CompactJacobianKeepsRowSumsOnTheCompactStencil) {
  check_compact<2>(make_case<2>(box_with_wall(12), 0.8, false, 9));
  check_compact<2>(make_case<2>(test_grids::curved_box_two_blocks(8), 0.6, true, 10));
  check_compact<3>(make_case<3>(test_grids::extrude(box_with_wall(8), 0.5), 0.8, false, 11));
  check_compact<3>(make_case<3>(test_grids::warped_c_wing(), 0.8, true, 38));
}

// The chain rule through the face state (flux_jacobian.hpp: Roe flux by AD,
// reconstruction derivatives by hand) against the full AD of the face kernel,
// face by face and block by block, to round-off relative to the face's
// largest entry: the same matrices as before.
template <int D> void check_chain_rule(const Case<D> &c) {
  constexpr int NV = D + 2;
  const auto g = compute_geometry(c.conn, c.X.data(), c.Xdot.data());
  std::vector<FaceJacobian<D>> ref;
  for_each_face_jacobian_full_ad<D>(c.conn, c.s, g, c.q.data(),
                                    [&](std::size_t, const FaceJacobian<D> &J) { ref.push_back(J); });
  ASSERT_EQ(ref.size(), c.conn.faces.size());
  double worst = 0.0;
  std::size_t n_faces = 0;
  for_each_face_jacobian<D>(c.conn, c.s, g, c.q.data(), [&](std::size_t fi, const FaceJacobian<D> &J) {
    ++n_faces;
    const FaceJacobian<D> &R = ref[fi];
    EXPECT_EQ(J.cell, R.cell) << "face " << fi;
    double scale = 0.0, err = 0.0, fscale = 0.0, ferr = 0.0;
    for (int k = 0; k < 4; ++k) {
      scale = std::max(scale, R.dF[k].cwiseAbs().maxCoeff());
      err = std::max(err, (J.dF[k] - R.dF[k]).cwiseAbs().maxCoeff());
    }
    for (int m = 0; m < NV; ++m) fscale = std::max(fscale, std::abs(R.F[m])), ferr = std::max(ferr, std::abs(J.F[m] - R.F[m]));
    EXPECT_LE(err, 1e-13 * scale) << "face " << fi << " (boundary " << c.conn.faces[fi].boundary << ")";
    EXPECT_LE(ferr, 1e-14 * fscale) << "face " << fi;
    worst = std::max(worst, err / std::max(scale, 1e-300));
  });
  EXPECT_EQ(n_faces, ref.size());
  std::printf("  chain rule vs full AD: worst block error / face scale = %.2e over %zu faces\n", worst, n_faces);
}

TEST(JacobianChainRule, MatchesTheFullAdFaceByFace) {
  check_chain_rule<2>(make_case<2>(box_with_wall(12), 0.8, false, 1));
  check_chain_rule<2>(make_case<2>(box_with_wall(12), 1.4, false, 2));
  check_chain_rule<2>(make_case<2>(box_with_wall(12), 0.7, true, 3));
  check_chain_rule<2>(make_case<2>(test_grids::curved_box_two_blocks(8), 0.6, true, 10));
  auto first = make_case<2>(box_with_wall(10), 0.8, false, 4);
  first.s.muscl.order = Reconstruction::FirstOrder;
  check_chain_rule<2>(first);
  auto frozen = make_case<2>(box_with_wall(12), 0.8, true, 5);
  frozen.s.muscl.frozen_limiter = true;
  check_chain_rule<2>(frozen);
  for (bool moving : {false, true}) {
    auto c = make_case<2>(box_with_wall(12), 0.7, moving, 12);
    FlowSpec f;
    f.mach = 0.7;
    f.alpha_deg = 0.05 * 180.0 / M_PI;
    set_farfield_vortex<2>(c.s, c.conn, c.X, f);
    check_chain_rule<2>(c);
  }
  check_chain_rule<3>(make_case<3>(test_grids::extrude(box_with_wall(8), 0.5), 0.8, false, 5));
  check_chain_rule<3>(make_case<3>(test_grids::extrude(box_with_wall(8), 0.5), 1.4, true, 6));
  auto frozen3 = make_case<3>(test_grids::extrude(box_with_wall(8), 0.5), 0.8, false, 7);
  frozen3.s.muscl.frozen_limiter = true;
  check_chain_rule<3>(frozen3);
  auto first3 = make_case<3>(test_grids::extrude(box_with_wall(8), 0.5), 0.8, false, 8);
  first3.s.muscl.order = Reconstruction::FirstOrder;
  check_chain_rule<3>(first3);
  const Grid wing = test_grids::warped_c_wing();
  check_chain_rule<3>(make_case<3>(wing, 0.8, false, 39));
  check_chain_rule<3>(make_case<3>(wing, 1.4, true, 40));
  auto frozen_wing = make_case<3>(wing, 0.8, true, 41);
  frozen_wing.s.muscl.frozen_limiter = true;
  check_chain_rule<3>(frozen_wing);
}

// The reconstruction's derivatives by hand (muscl_jacobian.hpp) against AD of
// muscl_face_state itself, on random differences from tiny (ε dominates) to
// O(1) (the limiter at work), exact and frozen limiter.
template <int D> void check_muscl_jacobian(bool frozen) {
  constexpr int NV = D + 2;
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 3 * NV, 1>>;
  MusclOptions opt;
  opt.frozen_limiter = frozen;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double size = std::pow(10.0, -4.0 + 4.0 * (trial % 5) / 4.0);
    State<double, D> q[3], eps;
    State<AD, D> qa[3];
    for (int m = 0; m < NV; ++m) eps[m] = 1e-5 * (1.0 + m);
    for (int k = 0; k < 3; ++k)
      for (int m = 0; m < NV; ++m) {
        q[k][m] = 1.0 + m + size * u(rng);
        qa[k][m] = AD(q[k][m], 3 * NV, k * NV + m);
      }
    const MusclJacobian<D> J = muscl_face_state_jacobian<D>(q[0], q[1], q[2], opt, eps);
    const State<AD, D> f = muscl_face_state<D>(qa[0], qa[1], qa[2], opt, eps);
    for (int k = 0; k < 3; ++k)
      for (int m = 0; m < NV; ++m)
        for (int n = 0; n < NV; ++n)
          ASSERT_NEAR(J.block(k)(m, n), f[m].derivatives()[k * NV + n], 1e-14)
              << "trial " << trial << " cell " << k << " (" << m << ", " << n << ")";
  }
}

TEST(JacobianChainRule, MusclDerivativesMatchAd) {
  for (bool frozen : {false, true}) {
    check_muscl_jacobian<2>(frozen);
    check_muscl_jacobian<3>(frozen);
  }
}

// The Roe blocks by hand (roe_jacobian.hpp) against one AD pass of roe_flux
// with 2·NV derivatives (the path they replaced), on random states and
// moving faces: value to 1e-14 and blocks to 1e-13 relative to the largest
// entry, with states placed so that the entropy fix's smoothed branch is
// taken for each of U − c, U and U + c (and the plain |λ| branch).
template <int D> void check_roe_blocks_by_hand() {
  constexpr int NV = D + 2;
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 2 * NV, 1>>;
  const Gas gas;
  RoeOptions opt;
  std::mt19937 rng(33 + D);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int smoothed[3] = {0, 0, 0}, plain = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 3000; ++trial) {
    Vector<double, D> n;
    double nn = 0.0;
    for (int d = 0; d < D; ++d) n[d] = u(rng), nn += n[d] * n[d];
    for (int d = 0; d < D; ++d) n[d] /= std::sqrt(nn);
    const double v_n = trial % 2 ? 0.2 * u(rng) : 0.0;
    // side L: sound speed c ~ 1, normal velocity at a chosen wave's zero
    // (−c, 0, +c) or anywhere; side R a perturbation of it of size `jump`
    Primitive<double, D> wL;
    wL.rho = 1.0 + 0.5 * u(rng);
    wL.p = (1.0 + 0.5 * u(rng)) / gas.gamma;
    const double cL = std::sqrt(gas.gamma * wL.p / wL.rho);
    const int wave = trial % 4; // 0, 1, 2: near λ = U − c, U, U + c; 3: anywhere
    const double target = wave == 3 ? 2.0 * u(rng) : v_n + (wave - 1) * cL + 0.02 * cL * u(rng);
    for (int d = 0; d < D; ++d) wL.u[d] = 0.5 * u(rng);
    double un = dot<D>(wL.u, n);
    for (int d = 0; d < D; ++d) wL.u[d] += (target - un) * n[d];
    const double jump = std::pow(10.0, -3.0 + 3.0 * u(rng) * u(rng));
    Primitive<double, D> wR = wL;
    wR.rho *= 1.0 + jump * u(rng);
    wR.p *= 1.0 + jump * u(rng);
    for (int d = 0; d < D; ++d) wR.u[d] += jump * u(rng);
    const State<double, D> qL = to_conserved<D>(wL, gas), qR = to_conserved<D>(wR, gas);

    const RoeJacobian<D> J = roe_flux_jacobian<D>(qL, qR, n, v_n, gas, opt);
    State<AD, D> a, b;
    for (int m = 0; m < NV; ++m) a[m] = AD(qL[m], 2 * NV, m), b[m] = AD(qR[m], 2 * NV, NV + m);
    const State<AD, D> F = roe_flux<D>(a, b, n, v_n, gas, opt);
    double fscale = 0.0, scale = 0.0;
    for (int m = 0; m < NV; ++m) {
      fscale = std::max(fscale, std::abs(F[m].value()));
      for (int k = 0; k < 2 * NV; ++k) scale = std::max(scale, std::abs(F[m].derivatives()[k]));
    }
    double err = 0.0;
    for (int m = 0; m < NV; ++m) {
      ASSERT_LE(std::abs(J.F[m] - F[m].value()), 1e-14 * fscale) << "trial " << trial << " component " << m;
      for (int k = 0; k < NV; ++k) {
        err = std::max(err, std::abs(J.dL(m, k) - F[m].derivatives()[k]));
        err = std::max(err, std::abs(J.dR(m, k) - F[m].derivatives()[NV + k]));
      }
    }
    ASSERT_LE(err, 1e-13 * scale) << "trial " << trial << " (wave " << wave << ", jump " << jump << ")";
    worst = std::max(worst, err / scale);
    // which branch of the entropy fix each eigenvalue took (Roe average ≈ side L here)
    const double sL = std::sqrt(wL.rho), sR = std::sqrt(wR.rho);
    double U = -v_n, H = 0.0, u2 = 0.0;
    for (int d = 0; d < D; ++d) {
      const double ud = (sL * wL.u[d] + sR * wR.u[d]) / (sL + sR);
      U += ud * n[d], u2 += ud * ud;
    }
    H = (sL * (qL[NV - 1] + wL.p) / wL.rho + sR * (qR[NV - 1] + wR.p) / wR.rho) / (sL + sR);
    const double c = std::sqrt((gas.gamma - 1.0) * (H - 0.5 * u2));
    const double delta = opt.entropy_fix * (std::sqrt(U * U + 1e-4 * c * c) + c);
    for (int k = 0; k < 3; ++k)
      if (std::abs(U + (k - 1) * c) < 0.99 * delta) ++smoothed[k];
      else if (k == 1 && std::abs(U) > 1.01 * delta) ++plain;
  }
  for (int k = 0; k < 3; ++k) EXPECT_GT(smoothed[k], 50) << "eigenvalue " << k << ": smoothed branch rarely taken";
  EXPECT_GT(plain, 500);
  std::printf("  Roe blocks by hand vs AD (D = %d): worst block error / largest entry %.2e; smoothed branch taken "
              "%d / %d / %d times for U - c / U / U + c\n",
              D, worst, smoothed[0], smoothed[1], smoothed[2]);
}

TEST(JacobianChainRule, RoeBlocksByHandMatchAd) {
  check_roe_blocks_by_hand<2>();
  check_roe_blocks_by_hand<3>();
}

// The assembly path (Roe blocks by hand) against the chain rule with the Roe
// blocks by AD, face by face on a rough 2D and 3D case: the same blocks to
// round-off (both are checked against the full AD above).
template <int D> void check_hand_against_ad_chain(const Case<D> &c) {
  const auto g = compute_geometry(c.conn, c.X.data(), c.Xdot.data());
  std::vector<FaceJacobian<D>> ref;
  for_each_face_jacobian<D>(
      c.conn, c.s, g, c.q.data(), [&](std::size_t, const FaceJacobian<D> &J) { ref.push_back(J); }, RoeBlocks::ByAd);
  std::size_t n = 0;
  for_each_face_jacobian<D>(c.conn, c.s, g, c.q.data(), [&](std::size_t fi, const FaceJacobian<D> &J) {
    double scale = 0.0, err = 0.0;
    for (int k = 0; k < 4; ++k) {
      scale = std::max(scale, ref[fi].dF[k].cwiseAbs().maxCoeff());
      err = std::max(err, (J.dF[k] - ref[fi].dF[k]).cwiseAbs().maxCoeff());
    }
    EXPECT_LE(err, 1e-13 * scale) << "face " << fi;
    ++n;
  });
  EXPECT_EQ(n, ref.size());
}

TEST(JacobianChainRule, RoeBlocksByHandInTheAssemblyPath) {
  check_hand_against_ad_chain<2>(make_case<2>(box_with_wall(12), 0.8, true, 51));
  check_hand_against_ad_chain<3>(make_case<3>(test_grids::warped_c_wing(), 0.8, true, 52));
}
