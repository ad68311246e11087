// The distributed residual and Jacobian against the serial ones (issue 16):
// run by ctest on 1, 2 and 3 ranks (an uneven split), on a 2D C-grid and a
// coarse C-H grid of the LANN wing. Every rank builds the global problem and
// evaluates the serial residual and Jacobian-vector product on it, then its
// part of the distributed ones (parallel/distributed_problem.hpp):
//   - the owned rows of the residual equal the serial rows bit for bit (the
//     same face fluxes summed in the same face order, the ghosts exchanged);
//   - the MPIBAIJ Jacobian (+ a diagonal) times a vector equals the serial
//     matrix-free product to 1e-14 of its largest entry (the same blocks,
//     summed in another order by the diagonal / off-diagonal parts);
//   - reassembling in place (the BAIJ value arrays) gives the same product;
//   - ‖R‖ over the ranks equals the serial norm to 1e-14, and gathering the
//     distributed state gives back the global one exactly;
//   - the time domain's step (unsteady_solver.hpp) on a pitching grid: the
//     rank's metrics and BDF2 face grid fluxes (swept volumes) of the moved,
//     replicated grid, the dual-time residual R + c V q + src on its owned
//     rows bit for bit, its Jacobian-vector product (grid fluxes in it) to
//     1e-14, the loads summed over the ranks to 1e-14, and the wall c_p
//     gathered in the global face order bit for bit.
#include <cmath>

#include "jacobian/jacobian_assembly.hpp"
#include "lann_for_tests.hpp"
#include "mesh/chgrid.hpp"
#include "mesh/grid_factory.hpp"
#include "mesh/motion_modes.hpp"
#include "parallel/distributed_problem.hpp"
#include "parallel/wall_reductions.hpp"
#include "mpi_agreement_for_tests.hpp"
#include "petsc_test_main.hpp"
#include "physics/surface.hpp"
#include "solvers/steady_solver.hpp"
#include "solvers/unsteady_dual_step.hpp"

using namespace sdeu;

namespace {

// The rank's MPIBAIJ matrix A = J(ql; geom) + diag (created here, the
// caller destroys it and x, y), y = A x with x the owned entries of the
// global v; *rel: the largest |y − yg| on the owned rows of every rank over
// max |yg|, *scale: max |yg|.
template <int D>
void distributed_product(const FlowProblem<D> &l, const Geometry<double> &geom, const std::vector<double> &ql,
                         const std::vector<PetscScalar> &diag, const std::vector<double> &v,
                         const std::vector<double> &yg, Mat *A, Vec *x, Vec *y, double *rel, double *scale) {
  constexpr int NV = D + 2;
  const LocalNumbering &num = l.halo->numbering();
  ASSERT_EQ(create_flow_matrix(l.halo->comm(), l.conn, NV, "agreement_", A, nullptr, &num), 0);
  ASSERT_EQ(assemble_flow_jacobian<D>(l.conn, l.scheme, geom, ql.data(), diag.data(), *A), 0);
  ASSERT_EQ(MatCreateVecs(*A, x, y), 0);
  PetscScalar *xx;
  ASSERT_EQ(VecGetArray(*x, &xx), 0);
  for (std::size_t i = 0; i < l.owned() * NV; ++i) xx[i] = v[test_grids::natural_entry(num, i, NV)];
  ASSERT_EQ(VecRestoreArray(*x, &xx), 0);
  ASSERT_EQ(MatMult(*A, *x, *y), 0);
  const PetscScalar *yy;
  double err = 0.0;
  *scale = 0.0;
  for (double a : yg) *scale = std::max(*scale, std::abs(a));
  ASSERT_EQ(VecGetArrayRead(*y, &yy), 0);
  for (std::size_t i = 0; i < l.owned() * NV; ++i) err = std::max(err, std::abs(PetscRealPart(yy[i]) - yg[test_grids::natural_entry(num, i, NV)]));
  ASSERT_EQ(VecRestoreArrayRead(*y, &yy), 0);
  *rel = l.halo->max(err) / *scale;
}

// `vortex`: with the far-field point vortex (2D), whose circulation is a sum
// over every rank's wall faces: the residual then agrees to 1e-14 (Γ summed
// in another order), and so do the rank-one term's u and w.
template <int D> void check_agreement(const Grid &grid, bool vortex = false) {
  constexpr int NV = D + 2;
  const MPI_Comm comm = PETSC_COMM_WORLD;
  const FlowProblem<D> g = test_grids::agreement_problem<D>(grid, vortex);
  const std::vector<double> qg = test_grids::wavy_state<D>(g);
  std::vector<double> Rg(g.unknowns());
  residual<D>(g.conn, g.scheme, g.geom, qg.data(), Rg.data());
  std::vector<double> diag_g(g.conn.cells), v(qg.size());
  for (std::size_t c = 0; c < g.conn.cells; ++c) diag_g[c] = 3.0 * g.geom.volume[c];
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::cos(0.73 * double(i));
  std::vector<double> yg = jacobian_times<D>(g.conn, g.scheme, g.geom, qg.data(), v.data());
  for (std::size_t i = 0; i < yg.size(); ++i) yg[i] += diag_g[i / NV] * v[i];

  FlowProblem<D> l;
  ASSERT_EQ(distribute_problem<D>(comm, g, &l), 0);
  const LocalNumbering &num = l.halo->numbering();
  EXPECT_EQ(long(l.halo->sum(double(l.owned()))), long(g.conn.cells));
  // the ghosts from the exchange, not from the global array
  std::vector<double> ql = l.halo->local_part(qg);
  std::fill(ql.begin() + long(l.owned() * NV), ql.end(), NAN);
  ASSERT_EQ(l.halo->exchange(ql.data()), 0);
  EXPECT_EQ(ql, l.halo->local_part(qg));

  std::vector<double> Rl(l.unknowns());
  residual<D>(l.conn, l.scheme, l.geom, ql.data(), Rl.data());
  std::size_t differ = 0;
  double r_scale = 0.0, r_err = 0.0;
  for (double a : Rg) r_scale = std::max(r_scale, std::abs(a));
  for (std::size_t i = 0; i < l.owned() * NV; ++i) {
    differ += Rl[i] != Rg[test_grids::natural_entry(num, i, NV)];
    r_err = std::max(r_err, std::abs(Rl[i] - Rg[test_grids::natural_entry(num, i, NV)]));
  }
  if (vortex) EXPECT_LE(l.halo->max(r_err), 1e-14 * r_scale);
  else EXPECT_EQ(differ, 0u) << "owned residual rows that differ from the serial ones";
  if (vortex) {
    const RankOneTerm tg = vortex_coupling<D>(g.conn, g.scheme, g.geom, qg.data());
    RankOneTerm tl = vortex_coupling<D>(l.conn, l.scheme, l.geom, ql.data());
    ASSERT_EQ(owned_rank_one<D>(l, &tl), 0);
    ASSERT_EQ(tl.w.size(), l.owned() * NV);
    double u_scale = 0.0, w_scale = 0.0, u_err = 0.0, w_err = 0.0;
    for (std::size_t i = 0; i < tg.u.size(); ++i) u_scale = std::max(u_scale, std::abs(tg.u[i])), w_scale = std::max(w_scale, std::abs(tg.w[i]));
    for (std::size_t i = 0; i < l.owned() * NV; ++i) {
      u_err = std::max(u_err, std::abs(tl.u[i] - tg.u[test_grids::natural_entry(num, i, NV)]));
      w_err = std::max(w_err, std::abs(tl.w[i] - tg.w[test_grids::natural_entry(num, i, NV)]));
    }
    EXPECT_GT(w_scale, 0.0);
    EXPECT_LE(l.halo->max(u_err), 1e-14 * u_scale);
    EXPECT_LE(l.halo->max(w_err), 1e-14 * w_scale);
  }

  std::vector<double> Rs;
  long bad_g = -1, bad_l = -1;
  const double norm_g = residual_norm<D>(g, qg.data(), Rs, &bad_g);
  const double norm_l = residual_norm<D>(l, ql.data(), Rs, &bad_l);
  EXPECT_NEAR(norm_l, norm_g, 1e-14 * norm_g);

  std::vector<double> back;
  ASSERT_EQ(l.halo->gather_all(ql.data(), &back), 0);
  EXPECT_EQ(back, qg);

  Mat A = nullptr;
  Vec x = nullptr, y = nullptr;
  std::vector<PetscScalar> diag_l(l.conn.cells);
  for (std::size_t c = 0; c < l.conn.cells; ++c) diag_l[c] = diag_g[std::size_t(num.cell_global[c])];
  double rel = NAN, scale = NAN;
  ASSERT_NO_FATAL_FAILURE(distributed_product<D>(l, l.geom, ql, diag_l, v, yg, &A, &x, &y, &rel, &scale));
  PetscPrintf(comm, "  %dD, %zu cells: max |J v (distributed) - J v (serial)| = %.2e of max |J v| = %.3e\n", D,
              g.conn.cells, rel, scale);
  EXPECT_LE(rel, 1e-14) << "max |J v (distributed) - J v (serial)| against max |J v| " << scale;
  // a second assembly goes straight into the BAIJ value arrays (diagonal
  // and off-diagonal parts): the same sums in the same order, the same product
  Vec y2;
  ASSERT_EQ(VecDuplicate(y, &y2), 0);
  ASSERT_EQ(assemble_flow_jacobian<D>(l.conn, l.scheme, l.geom, ql.data(), diag_l.data(), A), 0);
  ASSERT_EQ(MatMult(A, x, y2), 0);
  PetscBool same = PETSC_FALSE;
  ASSERT_EQ(VecEqual(y, y2, &same), 0);
  EXPECT_TRUE(same) << "the in-place reassembly changed J v";
  VecDestroy(&y2);
  MatInfo info;
  ASSERT_EQ(MatGetInfo(A, MAT_LOCAL, &info), 0);
  EXPECT_EQ(info.mallocs, 0.0) << "mallocs during assembly: the preallocation missed couplings";
  MatDestroy(&A);
  VecDestroy(&x);
  VecDestroy(&y);
}

// The second BDF2 step of a pitch oscillation (amplitude 2°, dt 0.1): the
// global problem's step against the rank's part.
template <int D> void check_time_step(const Grid &grid) {
  constexpr int NV = D + 2;
  const MPI_Comm comm = PETSC_COMM_WORLD;
  const FlowProblem<D> g = test_grids::agreement_problem<D>(grid);
  FlowProblem<D> l;
  ASSERT_EQ(distribute_problem<D>(comm, g, &l), 0);
  const LocalNumbering &num = l.halo->numbering();
  const std::vector<double> dX = grid_perturbation(g.conn, g.X, parse_mode("pitch", g.ref, 0.25, 0.75), {});
  const double dt = 0.1, a = 2.0 * M_PI / 180.0;
  std::vector<double> X1(g.X), X2(g.X);
  for (std::size_t i = 0; i < g.X.size(); ++i) X1[i] += 0.5 * a * dX[i], X2[i] += a * dX[i];
  const BdfCoefficients bdf = bdf_coefficients(true, dt);
  const std::vector<double> qg = test_grids::wavy_state<D>(g), qg_old = uniform_state<D>(g.conn, g.scheme.q_inf);
  const std::vector<double> ql = l.halo->local_part(qg), ql_old = l.halo->local_part(qg_old);
  struct Step {
    Geometry<double> geom;
    std::vector<double> R, src;
  };
  const auto step = [&](const FlowProblem<D> &p, const std::vector<double> &q, const std::vector<double> &q_old) {
    Step s;
    std::vector<double> dV;
    s.geom = step_geometry(p.conn, true, dt, X1, X2, swept_volumes(p.conn, g.X, X1), &dV);
    s.src = bdf_source(bdf, NV, compute_geometry(p.conn, X1.data()).volume, p.geom.volume, q, q_old);
    s.R.resize(p.unknowns());
    residual<D>(p.conn, p.scheme, s.geom, q.data(), s.R.data());
    for (std::size_t i = 0; i < s.R.size(); ++i) s.R[i] += bdf.c_new * s.geom.volume[i / NV] * q[i] + s.src[i];
    return s;
  };
  const Step sg = step(g, qg, qg_old), sl = step(l, ql, ql_old);
  double gf_scale = 0.0;
  for (double v : sg.geom.grid_flux) gf_scale = std::max(gf_scale, std::abs(v));
  EXPECT_GT(gf_scale, 0.0) << "the grid does not move";
  std::size_t differ = 0;
  for (std::size_t k = 0; k < num.face_global.size(); ++k) differ += sl.geom.grid_flux[k] != sg.geom.grid_flux[num.face_global[k]];
  EXPECT_EQ(differ, 0u) << "local BDF2 grid fluxes that differ from the serial ones";
  differ = 0;
  for (std::size_t i = 0; i < l.owned() * NV; ++i) differ += sl.R[i] != sg.R[test_grids::natural_entry(num, i, NV)];
  EXPECT_EQ(differ, 0u) << "owned rows of the dual-time residual that differ from the serial ones";

  // J v with the time term c_new V: the matrix of the inner Newton iteration
  std::vector<double> v(qg.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::cos(0.73 * double(i));
  std::vector<double> yg = jacobian_times<D>(g.conn, g.scheme, sg.geom, qg.data(), v.data());
  for (std::size_t i = 0; i < yg.size(); ++i) yg[i] += bdf.c_new * sg.geom.volume[i / NV] * v[i];
  Mat A = nullptr;
  Vec x = nullptr, y = nullptr;
  std::vector<PetscScalar> diag(l.conn.cells);
  for (std::size_t c = 0; c < l.conn.cells; ++c) diag[c] = bdf.c_new * sl.geom.volume[c];
  double rel = NAN, scale = NAN;
  ASSERT_NO_FATAL_FAILURE(distributed_product<D>(l, sl.geom, ql, diag, v, yg, &A, &x, &y, &rel, &scale));
  PetscPrintf(comm, "  %dD time step, %zu cells: max |J* v (distributed) - J* v (serial)| = %.2e of max |J* v| = %.3e\n",
              D, g.conn.cells, rel, scale);
  EXPECT_LE(rel, 1e-14);
  MatDestroy(&A);
  VecDestroy(&x);
  VecDestroy(&y);

  // loads on the moved grid, summed over the ranks; c_p in the global face order
  LoadAxes axes = g.axes;
  const Loads<double> Lg = integrate_loads<D, double>(g.conn, g.scheme, sg.geom, X2.data(), qg.data(), axes);
  const Loads<double> Ll = loads_over_ranks<D>(l, sl.geom, X2.data(), ql.data(), axes);
  PetscPrintf(comm, "  loads: |dC_L| %.1e, |dC_D| %.1e, |dC_M| %.1e\n", std::abs(Ll.CL - Lg.CL), std::abs(Ll.CD - Lg.CD),
              std::abs(Ll.CM - Lg.CM));
  EXPECT_NEAR(Ll.CL, Lg.CL, 1e-14 * std::max(1.0, std::abs(Lg.CL)));
  EXPECT_NEAR(Ll.CD, Lg.CD, 1e-14 * std::max(1.0, std::abs(Lg.CD)));
  EXPECT_NEAR(Ll.CM, Lg.CM, 1e-14 * std::max(1.0, std::abs(Lg.CM)));
  const auto cpg = surface_pressure<D, double>(g.conn, g.scheme, sg.geom, g.X.data(), qg.data(), g.axes.q_inf);
  const auto cpl = surface_pressure<D, double>(l.conn, l.scheme, sl.geom, l.X.data(), ql.data(), l.axes.q_inf);
  std::vector<std::size_t> faces;
  std::vector<double> rows;
  for (const auto &pt : cpl) faces.push_back(pt.face), rows.insert(rows.end(), {pt.x, pt.cp});
  ASSERT_EQ(gather_face_rows(l.halo.get(), faces, 2, &rows), 0);
  ASSERT_EQ(rows.size(), 2 * cpg.size());
  differ = 0;
  for (std::size_t k = 0; k < cpg.size(); ++k) differ += rows[2 * k] != cpg[k].x || rows[2 * k + 1] != cpg[k].cp;
  EXPECT_EQ(differ, 0u) << "gathered wall c_p that differs from the serial one";
}

} // namespace

TEST(MpiAgreement, CGridTimeStep) { check_time_step<2>(make_grid(test_grids::agreement_cgrid_spec(12))); }

TEST(MpiAgreement, WingGridTimeStep) { check_time_step<3>(test_grids::agreement_lann_grid()); }

TEST(MpiAgreement, CGridResidualAndJacobian) { check_agreement<2>(make_grid(test_grids::agreement_cgrid_spec(12))); }

TEST(MpiAgreement, CGridFarFieldVortex) {
  GridSpec gs = test_grids::agreement_cgrid_spec(4); // under two cell rings a rank on 3 ranks: wall faces whose LL cell is a ghost
  gs.farfield = 5.0;
  gs.wall_spacing = 0.1;
  check_agreement<2>(make_grid(gs), true);
}

TEST(MpiAgreement, WingGridResidualAndJacobian) { check_agreement<3>(test_grids::agreement_lann_grid()); }
