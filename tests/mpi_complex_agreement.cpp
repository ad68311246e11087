// The distributed frequency-domain operator and motion sources against the
// serial ones (issue 16): run by ctest on 1, 2 and 3 ranks (an uneven split),
// on a 2D C-grid (with and without the far-field vortex) and a coarse C-H
// grid of the LANN wing. Every rank builds the global problem and the serial
// quantities on it (PETSC_COMM_SELF), then its part of the distributed ones
// (parallel/distributed_problem.hpp), as sdeu lfd does (solvers/lfd_solver.cpp):
//   - A(ω) x = (∂R/∂q + iωV) x, the real-block shell operator with the ghosts
//     of x exchanged (jacobian/shifted_operator.hpp), one vector and two
//     stacked, equals the serial product on the owned rows to 1e-14 of its
//     largest entry (the same blocks and sums; with the vortex, wᵀx is summed
//     over the ranks in another order);
//   - the assembled MPIBAIJ preconditioning matrix (flow_matrix_from_csr with
//     the rank's numbering) times x equals the serial one's product to 1e-14;
//   - the motion sources ∂R/∂x·x̃, ∂R/∂ẋ·x̃ and (∂V/∂x·x̃) q̄ of a pitch and a
//     plunge mode, on the rank's local connectivity, equal the serial rows to
//     1e-14 of their largest entry (with the vortex: ∂Γ summed over ranks);
//   - lfd_loads of a test q̃ (pitch and plunge modes): C_L, C_D, C_M and the
//     generalized forces summed over the ranks' wall faces equal the serial
//     ones to 1e-14 of the largest (the sums in another order), the c_p
//     gathered on rank 0 equal the serial ones to 1e-14 (none on the other
//     ranks), and no rank holds a whole-grid vector (Halo::holds_global_vector).
#include <cmath>
#include <complex>

#include "jacobian/jacobian_assembly.hpp"
#include "jacobian/motion_sensitivity.hpp"
#include "jacobian/shifted_operator.hpp"
#include "lann_for_tests.hpp"
#include "mesh/chgrid.hpp"
#include "mesh/grid_factory.hpp"
#include "mesh/motion_modes.hpp"
#include "parallel/distributed_problem.hpp"
#include "mpi_agreement_for_tests.hpp"
#include "petsc_test_main.hpp"
#include "solvers/lfd_solver.hpp"
#include "solvers/steady_solver.hpp"

using namespace sdeu;

namespace {

// x_i of the global vector (stacked vector r: another phase)
PetscScalar test_vector(std::size_t i, int r) {
  return PetscScalar(std::cos(0.73 * double(i) + r), std::sin(0.41 * double(i) - 0.5 * r));
}

// max over the owned rows and the ranks of |a_local - a_global|, against max |a_global|
double owned_error(const Halo &h, const PetscScalar *local, const std::vector<PetscScalar> &global, int nv,
                   double *scale) {
  double s = 0.0, e = 0.0;
  for (const auto &a : global) s = std::max(s, std::abs(a));
  for (std::size_t i = 0; i < h.owned() * nv; ++i)
    e = std::max(e, std::abs(local[i] - global[test_grids::natural_entry(h.numbering(), i, nv)]));
  *scale = s;
  return h.max(e);
}

PetscErrorCode values(Vec v, std::vector<PetscScalar> *out) {
  const PetscScalar *a;
  PetscInt n;
  PetscFunctionBeginUser;
  PetscCall(VecGetLocalSize(v, &n));
  PetscCall(VecGetArrayRead(v, &a));
  out->assign(a, a + n);
  PetscCall(VecRestoreArrayRead(v, &a));
  PetscFunctionReturn(0);
}

// fill a (local part of a) vector of m stacked global vectors of n unknowns
// each; num: the rank's numbering (null: the global vector)
PetscErrorCode fill(Vec v, const LocalNumbering *num, std::size_t n_local, std::size_t m, int nv) {
  PetscScalar *a;
  PetscFunctionBeginUser;
  PetscCall(VecGetArray(v, &a));
  for (std::size_t r = 0; r < m; ++r)
    for (std::size_t i = 0; i < n_local; ++i) a[r * n_local + i] = test_vector(num ? test_grids::natural_entry(*num, i, nv) : i, int(r));
  PetscCall(VecRestoreArray(v, &a));
  PetscFunctionReturn(0);
}

template <int D> void check_agreement(const Grid &grid, bool vortex = false) {
  constexpr int NV = D + 2;
  const MPI_Comm comm = PETSC_COMM_WORLD;
  const double omega = 0.37, rho = 0.0;
  const FlowProblem<D> g = test_grids::agreement_problem<D>(grid, vortex);
  const std::vector<double> qg = test_grids::wavy_state<D>(g);
  const std::size_t n = g.unknowns();

  // serial: the whole problem on this rank alone
  BlockCsr Jg = flow_matrix_pattern(g.conn, NV);
  assemble_flow_jacobian<D>(g.conn, g.scheme, g.geom, qg.data(), Jg);
  ShiftedOperator opg;
  ASSERT_EQ(opg.setup(PETSC_COMM_SELF, Jg, g.geom.volume, vortex_coupling<D>(g.conn, g.scheme, g.geom, qg.data())), 0);
  opg.set_shift(rho, omega);
  Mat stacked_g;
  ASSERT_EQ(opg.create_stacked(2, &stacked_g), 0);
  Vec xg, yg, xg2, yg2;
  ASSERT_EQ(MatCreateVecs(opg.shifted(), &xg, &yg), 0);
  ASSERT_EQ(MatCreateVecs(stacked_g, &xg2, &yg2), 0);
  ASSERT_EQ(fill(xg, nullptr, n, 1, NV), 0);
  ASSERT_EQ(fill(xg2, nullptr, n, 2, NV), 0);
  ASSERT_EQ(MatMult(opg.shifted(), xg, yg), 0);
  ASSERT_EQ(MatMult(stacked_g, xg2, yg2), 0);
  std::vector<PetscScalar> diag_g(g.conn.cells);
  for (std::size_t c = 0; c < g.conn.cells; ++c) diag_g[c] = PetscScalar(0.2, omega) * g.geom.volume[c];
  Mat Pg;
  Vec zg;
  ASSERT_EQ(flow_matrix_from_csr(PETSC_COMM_SELF, Jg, diag_g.data(), "agreement_", &Pg), 0);
  ASSERT_EQ(VecDuplicate(yg, &zg), 0);
  ASSERT_EQ(MatMult(Pg, xg, zg), 0);
  DeformationOptions deformation;
  deformation.decay_radius = 5.0;
  const std::vector<MotionMode> modes = {parse_mode("pitch", g.ref, 0.25, 0.75), parse_mode("plunge", g.ref, 0.25, 0.75)};
  const std::vector<std::vector<double>> dX = grid_perturbations(g.conn, g.X, modes, deformation);
  const std::vector<MotionSource> Sg = motion_sources<D>(g.conn, g.scheme, g.X, qg, dX);

  // distributed: this rank's part, as setup_lfd_system builds it
  FlowProblem<D> l;
  ASSERT_EQ(distribute_problem<D>(comm, g, &l), 0);
  const Halo &h = *l.halo;
  const std::vector<double> ql = h.local_part(qg);
  const std::size_t owned = l.owned();
  BlockCsr Jl = flow_matrix_pattern(l.conn, NV);
  assemble_flow_jacobian<D>(l.conn, l.scheme, l.geom, ql.data(), Jl);
  Jl = leading_rows(std::move(Jl), owned);
  RankOneTerm tl = vortex_coupling<D>(l.conn, l.scheme, l.geom, ql.data());
  ASSERT_EQ(owned_rank_one<D>(l, &tl), 0);
  const std::vector<double> vl(l.geom.volume.begin(), l.geom.volume.begin() + long(owned));
  ShiftedOperator opl;
  ASSERT_EQ(opl.setup(comm, Jl, vl, tl, l.halo), 0);
  opl.set_shift(rho, omega);
  Mat stacked_l;
  ASSERT_EQ(opl.create_stacked(2, &stacked_l), 0);
  Vec xl, yl, xl2, yl2;
  ASSERT_EQ(MatCreateVecs(opl.shifted(), &xl, &yl), 0);
  ASSERT_EQ(MatCreateVecs(stacked_l, &xl2, &yl2), 0);
  ASSERT_EQ(fill(xl, &h.numbering(), owned * NV, 1, NV), 0);
  ASSERT_EQ(MatMult(opl.shifted(), xl, yl), 0);
  {
    PetscScalar *a;
    ASSERT_EQ(VecGetArray(xl2, &a), 0);
    for (int r = 0; r < 2; ++r)
      for (std::size_t i = 0; i < owned * NV; ++i) a[r * owned * NV + i] = test_vector(test_grids::natural_entry(h.numbering(), i, NV), r);
    ASSERT_EQ(VecRestoreArray(xl2, &a), 0);
  }
  ASSERT_EQ(MatMult(stacked_l, xl2, yl2), 0);

  std::vector<PetscScalar> a, b, a2, b2;
  ASSERT_EQ(values(yg, &a), 0);
  ASSERT_EQ(values(yl, &b), 0);
  double scale = 0.0;
  double err = owned_error(h, b.data(), a, NV, &scale);
  PetscPrintf(comm, "  %dD, %zu cells%s: A(w) x owned rows within %.2e of max |A(w) x| = %.3e\n", D, g.conn.cells,
              vortex ? ", far-field vortex" : "", err / scale, scale);
  EXPECT_GT(scale, 0.0);
  EXPECT_LE(err, 1e-14 * scale) << "A(omega) x, distributed against serial";
  ASSERT_EQ(values(yg2, &a2), 0);
  ASSERT_EQ(values(yl2, &b2), 0);
  for (int r = 0; r < 2; ++r) {
    const std::vector<PetscScalar> ar(a2.begin() + long(r * n), a2.begin() + long((r + 1) * n));
    err = owned_error(h, b2.data() + r * owned * NV, ar, NV, &scale);
    EXPECT_LE(err, 1e-14 * scale) << "stacked vector " << r;
  }

  // the MPIBAIJ preconditioning matrix (a PETSc PC's: block Jacobi, ASM)
  std::vector<PetscScalar> diag_l(owned);
  for (std::size_t c = 0; c < owned; ++c) diag_l[c] = diag_g[std::size_t(h.numbering().cell_global[c])];
  Mat Pl;
  Vec zl;
  ASSERT_EQ(flow_matrix_from_csr(comm, Jl, diag_l.data(), "agreement_", &Pl, nullptr, &h.numbering()), 0);
  ASSERT_EQ(VecDuplicate(yl, &zl), 0);
  ASSERT_EQ(MatMult(Pl, xl, zl), 0);
  ASSERT_EQ(values(zg, &a), 0);
  ASSERT_EQ(values(zl, &b), 0);
  err = owned_error(h, b.data(), a, NV, &scale);
  PetscPrintf(comm, "    MPIBAIJ (J + sV) x within %.2e of max = %.3e\n", err / scale, scale);
  EXPECT_LE(err, 1e-14 * scale) << "assembled preconditioning matrix times x";
  MatInfo info;
  ASSERT_EQ(MatGetInfo(Pl, MAT_LOCAL, &info), 0);
  EXPECT_EQ(info.mallocs, 0.0) << "mallocs during assembly: the preallocation missed couplings";

  // motion sources on the rank's local connectivity
  const std::vector<MotionSource> Sl = motion_sources<D>(l.conn, l.scheme, l.X, ql, dX);
  ASSERT_EQ(Sl.size(), Sg.size());
  for (std::size_t j = 0; j < Sg.size(); ++j) {
    const std::vector<double> *pairs[3][2] = {{&Sg[j].dR_dx, &Sl[j].dR_dx},
                                              {&Sg[j].dR_dxdot, &Sl[j].dR_dxdot},
                                              {&Sg[j].dV_q, &Sl[j].dV_q}};
    const char *names[3] = {"dR/dx x~", "dR/dxdot x~", "(dV/dx x~) q"};
    for (int k = 0; k < 3; ++k) {
      const std::vector<PetscScalar> sg(pairs[k][0]->begin(), pairs[k][0]->end());
      const std::vector<PetscScalar> sl(pairs[k][1]->begin(), pairs[k][1]->end());
      ASSERT_EQ(sl.size(), l.unknowns());
      err = owned_error(h, sl.data(), sg, NV, &scale);
      PetscPrintf(comm, "    mode %s, %-13s owned rows within %.2e of max = %.3e\n", modes[j].name.c_str(), names[k],
                  err / scale, scale);
      EXPECT_GT(scale, 0.0) << names[k];
      EXPECT_LE(err, 1e-14 * scale) << "motion source " << names[k] << " of mode " << modes[j].name;
    }
  }

  for (Mat *m : {&stacked_g, &Pg, &stacked_l, &Pl}) MatDestroy(m);
  for (Vec *v : {&xg, &yg, &xg2, &yg2, &zg, &xl, &yl, &xl2, &yl2, &zl}) VecDestroy(v);
}

// lfd_loads on the rank's wall faces, summed, against the serial loads
template <int D> void check_loads(const Grid &grid, bool vortex = false) {
  constexpr int NV = D + 2;
  const MPI_Comm comm = PETSC_COMM_WORLD;
  PetscMPIInt rank, size;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const FlowProblem<D> g = test_grids::agreement_problem<D>(grid, vortex);
  const std::vector<double> qg = test_grids::wavy_state<D>(g);
  LfdOptions o;
  o.modes = {"pitch", "plunge"};
  o.quiet = true;
  LfdSystem serial, dist;
  LfdSummary summary;
  ASSERT_EQ(setup_lfd_system<D>(PETSC_COMM_SELF, g, qg, o, &serial, &summary), 0);
  ASSERT_EQ(setup_lfd_system<D>(comm, g, qg, o, &dist, &summary), 0);
  Vec xg, xl;
  ASSERT_EQ(VecCreateSeq(PETSC_COMM_SELF, PetscInt(g.unknowns()), &xg), 0);
  ASSERT_EQ(fill(xg, nullptr, g.unknowns(), 1, NV), 0);
  const std::size_t owned = dist.halo ? dist.halo->owned() : g.conn.cells;
  ASSERT_EQ(VecCreateMPI(comm, PetscInt(owned * NV), PetscInt(g.unknowns()), &xl), 0);
  { // the serial vector's values at the owned cells' global ids
    PetscScalar *a;
    ASSERT_EQ(VecGetArray(xl, &a), 0);
    for (std::size_t c = 0; c < owned; ++c)
      for (int m = 0; m < NV; ++m) {
        const std::size_t id = dist.halo ? std::size_t(dist.halo->numbering().cell_global[c]) : c;
        a[NV * c + m] = test_vector(NV * id + std::size_t(m), 0);
      }
    ASSERT_EQ(VecRestoreArray(xl, &a), 0);
  }
  for (std::size_t j = 0; j < o.modes.size(); ++j) {
    LfdEntry a, b;
    ASSERT_EQ(lfd_loads<D>(g, qg, serial, j, 0.1, 0.37, xg, &a), 0);
    ASSERT_EQ(lfd_loads<D>(g, qg, dist, j, 0.1, 0.37, xl, &b), 0);
    std::vector<cplx> va = {a.CL, a.CD, a.CM}, vb = {b.CL, b.CD, b.CM};
    va.insert(va.end(), a.generalized_force.begin(), a.generalized_force.end());
    vb.insert(vb.end(), b.generalized_force.begin(), b.generalized_force.end());
    ASSERT_EQ(va.size(), vb.size());
    double scale = 0.0, err = 0.0, cp_scale = 0.0, cp_err = 0.0;
    for (std::size_t i = 0; i < va.size(); ++i) scale = std::max(scale, std::abs(va[i])), err = std::max(err, std::abs(va[i] - vb[i]));
    if (rank == 0) {
      ASSERT_EQ(b.cp.size(), a.cp.size()) << "c_p gathered on rank 0";
      for (std::size_t i = 0; i < a.cp.size(); ++i)
        cp_scale = std::max(cp_scale, std::abs(a.cp[i])), cp_err = std::max(cp_err, std::abs(a.cp[i] - b.cp[i]));
    } else
      EXPECT_TRUE(b.cp.empty()) << "c_p on a rank other than 0";
    PetscPrintf(comm, "  %dD%s, mode %s: loads and GAFs summed over %d ranks within %.2e of max = %.3e; c_p on rank 0 "
                "within %.2e of max = %.3e\n", D, vortex ? " (vortex)" : "", o.modes[j].c_str(), int(size), err / scale,
                scale, cp_err / cp_scale, cp_scale);
    EXPECT_GT(scale, 0.0);
    EXPECT_LE(err, 1e-14 * scale) << "loads of mode " << o.modes[j];
    if (rank == 0) {
      EXPECT_LE(cp_err, 1e-14 * cp_scale) << "c_p of mode " << o.modes[j];
    }
  }
  if (dist.halo) {
    EXPECT_FALSE(dist.halo->holds_global_vector()) << "a whole-grid vector on a rank of the lfd";
  }
  VecDestroy(&xg);
  VecDestroy(&xl);
}

} // namespace

TEST(MpiComplexAgreement, LfdLoadsSummedOverRanks) {
  check_loads<2>(make_grid(test_grids::agreement_cgrid_spec(12)));
  GridSpec gs = test_grids::agreement_cgrid_spec(4); // wall faces whose LL cell is a ghost on 3 ranks
  gs.farfield = 5.0;
  gs.wall_spacing = 0.1;
  check_loads<2>(make_grid(gs), true);
  check_loads<3>(test_grids::agreement_lann_grid());
}

TEST(MpiComplexAgreement, CGridOperatorAndSources) { check_agreement<2>(make_grid(test_grids::agreement_cgrid_spec(12))); }

TEST(MpiComplexAgreement, CGridFarFieldVortex) {
  // under two cell rings a rank on 3 ranks: wall faces whose LL cell is a ghost
  GridSpec gs = test_grids::agreement_cgrid_spec(4);
  gs.farfield = 5.0;
  gs.wall_spacing = 0.1;
  check_agreement<2>(make_grid(gs), true);
}

TEST(MpiComplexAgreement, WingGridOperatorAndSources) { check_agreement<3>(test_grids::agreement_lann_grid()); }
