#include "solvers/lfd_solver.hpp"

#include "jacobian/jacobian_assembly.hpp"
#include "jacobian/motion_sensitivity.hpp"
#include "mesh/mode_kinematics.hpp"
#include "parallel/distributed_problem.hpp"
#include "physics/surface.hpp"

namespace sdeu {

namespace {

struct LfdEvents {
  PetscLogEvent source = 0, assembly = 0, setup = 0, loads = 0;
};

// registered once per process (lfd_loads runs once per solve)
PetscErrorCode lfd_events(LfdEvents *out) {
  static LfdEvents events;
  static bool registered = false;
  LfdEvents *ev = &events;
  PetscClassId cid;
  PetscFunctionBeginUser;
  *out = events;
  if (registered) PetscFunctionReturn(0);
  registered = true;
  PetscCall(PetscClassIdRegister("sdeu lfd", &cid));
  PetscCall(PetscLogEventRegister("LfdMotionSource", cid, &ev->source));
  PetscCall(PetscLogEventRegister("LfdJacAssem", cid, &ev->assembly));
  PetscCall(PetscLogEventRegister("LfdSolverSetUp", cid, &ev->setup));
  PetscCall(PetscLogEventRegister("LfdLoads", cid, &ev->loads));
  *out = events;
  PetscFunctionReturn(0);
}

// The values of x in the global (natural) order, on every rank (one rank:
// x's own; more than one: gathered, as the loads and the field output want
// them, and ordered back from the partition's PETSc order by the halo)
PetscErrorCode global_values(Vec x, const Halo *halo, std::vector<PetscScalar> *out) {
  PetscInt n, N;
  const PetscScalar *a;
  PetscFunctionBeginUser;
  PetscCall(VecGetLocalSize(x, &n));
  PetscCall(VecGetSize(x, &N));
  if (n == N) {
    PetscCall(VecGetArrayRead(x, &a));
    out->assign(a, a + n);
    PetscCall(VecRestoreArrayRead(x, &a));
    PetscFunctionReturn(0);
  }
  VecScatter to_all;
  Vec all;
  PetscCall(VecScatterCreateToAll(x, &to_all, &all));
  PetscCall(VecScatterBegin(to_all, x, all, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(to_all, x, all, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecGetArrayRead(all, &a));
  out->assign(a, a + N);
  PetscCall(VecRestoreArrayRead(all, &a));
  if (halo) halo->to_natural_order(out);
  PetscCall(VecScatterDestroy(&to_all));
  PetscCall(VecDestroy(&all));
  PetscFunctionReturn(0);
}

} // namespace

template <int D>
PetscErrorCode setup_lfd_system(MPI_Comm comm, const FlowProblem<D> &p, const std::vector<double> &qbar,
                                const LfdOptions &o, LfdSystem *sys, LfdSummary *summary,
                                const std::function<PetscErrorCode()> &after_setup) {
  constexpr int NV = D + 2;
  LfdEvents ev;
  PetscFunctionBeginUser;
  PetscCall(lfd_events(&ev));
  // on more than one rank the sources and the Jacobian are this rank's part
  // (its owned rows), built on its local connectivity; one rank: p itself
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  FlowProblem<D> part;
  std::vector<double> q_part;
  if (size > 1) {
    PetscCall(distribute_problem<D>(comm, p, &part));
    q_part = part.halo->local_part(qbar);
    sys->halo = part.halo;
  }
  const FlowProblem<D> &pl = size > 1 ? part : p;
  const std::vector<double> &ql = size > 1 ? q_part : qbar;
  const std::size_t owned = pl.owned();
  // the owned rows of a local array (one rank: all of it)
  const auto owned_part = [&](std::vector<double> &v) { v.resize(owned * NV); };

  // modes, grid perturbations, motion sources
  std::vector<MotionMode> &modes = sys->modes;
  double t0 = MPI_Wtime();
  PetscCall(PetscLogEventBegin(ev.source, 0, 0, 0, 0));
  try {
    for (const auto &name : o.modes) modes.push_back(parse_mode(name, p.ref, o.pitch_axis, o.flap_hinge));
    DeformationOptions deformation = o.deformation;
    deformation.decay_radius *= p.ref.chord; // given in c_ref
    sys->dX = grid_perturbations(p.conn, p.X, modes, deformation);
    sys->source = motion_sources<D>(pl.conn, pl.scheme, pl.X, ql, sys->dX);
    for (MotionSource &m : sys->source) {
      owned_part(m.dR_dx);
      owned_part(m.dR_dxdot);
      owned_part(m.dV_q);
    }
    for (std::size_t j = 0; j < modes.size(); ++j) {
      // the moment axis moves with the body in rigid-body and flap modes; a
      // surface mode from a file has no body motion to carry it: axis fixed
      double ref[3] = {p.axes.moment_axis, 0.0, 0.0};
      ref[up_axis<D>()] = p.axes.reference_up;
      std::array<double, 3> d;
      body_point_displacement(modes[j], D, ref, d.data());
      sys->dref.push_back(d);
    }
  } catch (const std::exception &e) {
    SETERRQ(comm, PETSC_ERR_USER_INPUT, "%s", e.what());
  }
  PetscCall(PetscLogEventEnd(ev.source, 0, 0, 0, 0));
  summary->seconds_source = MPI_Wtime() - t0;
  summary->modes = modes;
  summary->grid_perturbation = sys->dX;

  // virtual displacements of the modes at the wall faces and their second
  // variations, for the generalized forces (mesh/mode_kinematics.hpp)
  const auto sp = surface_pressure<D, double>(p.conn, p.scheme, p.geom, p.X.data(), qbar.data(), p.axes.q_inf);
  std::vector<std::size_t> wall_faces;
  for (const auto &pt : sp) wall_faces.push_back(pt.face);
  try {
    sys->gaf = gaf_weights(p.conn, p.X, modes, wall_faces);
  } catch (const std::exception &e) {
    SETERRQ(comm, PETSC_ERR_PLIB, "%s", e.what());
  }
  summary->cp_x.clear();
  summary->cp_y.clear();
  summary->cp_mean.clear();
  for (const auto &pt : sp) {
    summary->cp_x.push_back(pt.x);
    summary->cp_y.push_back(D == 2 ? pt.y : pt.z);
    summary->cp_mean.push_back(pt.cp);
  }

  // ∂R/∂q once (exact, or with the limiter frozen as in the paper)
  Scheme<D> scheme = pl.scheme;
  scheme.muscl.frozen_limiter = o.frozen_limiter;
  t0 = MPI_Wtime();
  PetscCall(PetscLogEventBegin(ev.assembly, 0, 0, 0, 0));
  BlockCsr J = flow_matrix_pattern(pl.conn, NV);
  assemble_flow_jacobian<D>(pl.conn, scheme, pl.geom, ql.data(), J);

  // the preconditioning matrix: J itself, the first-order Jacobian (always
  // for the pseudo-time marching, + V/Δτ, Δτ the local step at CFL
  // pseudo_cfl), or J compressed onto the compact stencil
  BlockCsr J1;
  std::vector<int> lump;
  std::vector<double> diag;
  const char *pc_label = "";
  if (o.pseudo_time || o.pc_matrix == LfdOptions::PcMatrix::FirstOrder) {
    pc_label = "first-order Jacobian: ";
    Scheme<D> first = scheme;
    first.muscl.order = Reconstruction::FirstOrder;
    J1 = flow_matrix_pattern(pl.conn, NV, true);
    assemble_flow_jacobian<D>(pl.conn, first, pl.geom, ql.data(), J1);
  } else if (o.pc_matrix == LfdOptions::PcMatrix::Compact) {
    pc_label = "compact Jacobian: ";
    J1 = flow_matrix_pattern(pl.conn, NV, true, false); // values: J lumped, in the factorization
    // (on a rank's part a coupling across the cut whose middle cell is a
    // ghost, with an incomplete row, goes to the diagonal instead)
    lump = compact_map(J, J1);
  }
  if (o.pseudo_time) {
    const std::vector<double> rad = spectral_radius<D>(pl, ql.data());
    for (std::size_t c = 0; c < owned; ++c) diag.push_back(rad[c] / o.pseudo_cfl);
  }
  RankOneTerm vortex = vortex_coupling<D>(pl.conn, scheme, pl.geom, ql.data());
  std::vector<double> volume(pl.geom.volume.begin(), pl.geom.volume.begin() + long(owned));
  if (size > 1) { // the owned rows (an owned row's entries map to entries of the same row of J1)
    J = leading_rows(std::move(J), owned);
    if (J1.rows() > 0) J1 = leading_rows(std::move(J1), owned);
    if (!lump.empty()) lump.resize(J.col.size());
    PetscCall(owned_rank_one<D>(pl, &vortex));
  }
  summary->seconds_assembly = MPI_Wtime() - t0;
  PetscCall(PetscLogEventEnd(ev.assembly, 0, 0, 0, 0));
  PetscCall(PetscLogEventBegin(ev.setup, 0, 0, 0, 0));
  PetscCall(sys->solver.setup(comm, std::move(J), std::move(J1), diag, volume, o.solver, o.pseudo_time,
                              std::move(lump), std::move(vortex), sys->halo));
  PetscCall(PetscLogEventEnd(ev.setup, 0, 0, 0, 0));
  summary->solver = pc_label + sys->solver.description();
  if (after_setup) PetscCall(after_setup());
  PetscFunctionReturn(0);
}

PetscErrorCode lfd_right_hand_side(const LfdSystem &sys, std::size_t j, double rho, double omega, Vec b) {
  const MotionSource &S = sys.source.at(j);
  PetscScalar *bb;
  PetscFunctionBeginUser;
  PetscCall(VecGetArray(b, &bb));
  const PetscScalar s(rho, omega);
  for (std::size_t i = 0; i < S.dR_dx.size(); ++i) bb[i] = -(S.dR_dx[i] + s * (S.dR_dxdot[i] + S.dV_q[i]));
  PetscCall(VecRestoreArray(b, &bb));
  PetscFunctionReturn(0);
}

template <int D>
PetscErrorCode lfd_loads(const FlowProblem<D> &p, const std::vector<double> &qbar, const LfdSystem &sys,
                         std::size_t j, double rho, double omega, Vec x, LfdEntry *e) {
  LfdEvents ev;
  std::vector<PetscScalar> xx;
  PetscFunctionBeginUser;
  PetscCall(lfd_events(&ev));
  std::vector<double> re(qbar.size()), im(qbar.size()), wx(p.X.size()), rx;
  // on more than one rank q̃ gathered: the loads, c_p and GAF of the global
  // problem on every rank, the same sums in the same order as on one rank
  PetscCall(global_values(x, sys.halo.get(), &xx));
  PetscCheck(xx.size() == qbar.size(), PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "lfd_loads: %zu values of q~ for %zu unknowns",
             xx.size(), qbar.size());
  for (std::size_t i = 0; i < qbar.size(); ++i) re[i] = PetscRealPart(xx[i]), im[i] = PetscImaginaryPart(xx[i]);
  // L̃ = [∂L/∂q Re q̃ + ∂L/∂x x̃ + ρ ∂L/∂ẋ x̃] + i[∂L/∂q Im q̃ + ω ∂L/∂ẋ x̃]; the
  // moment reference point and the virtual displacements move with x̃, in phase
  PetscCall(PetscLogEventBegin(ev.loads, 0, 0, 0, 0));
  const std::vector<double> &dX = sys.dX.at(j);
  for (std::size_t i = 0; i < wx.size(); ++i) wx[i] = omega * dX[i];
  if (rho != 0.0)
    for (double v : dX) rx.push_back(rho * v);
  const auto t_re = load_tangent<D>(p.conn, p.scheme, p.axes, p.X, qbar, &re, &dX, rx.empty() ? nullptr : &rx,
                                    sys.gaf.h, sys.dref[j].data(), &sys.gaf.H[j]);
  const auto t_im = load_tangent<D>(p.conn, p.scheme, p.axes, p.X, qbar, &im, nullptr, &wx, sys.gaf.h);
  PetscCall(PetscLogEventEnd(ev.loads, 0, 0, 0, 0));
  e->mode = sys.modes[j].name;
  e->CL = cplx(t_re.CL, t_im.CL);
  e->CD = cplx(t_re.CD, t_im.CD);
  e->CM = cplx(t_re.CM, t_im.CM);
  e->cp.clear();
  for (std::size_t f = 0; f < t_re.cp.size(); ++f) e->cp.push_back(cplx(t_re.cp[f], t_im.cp[f]));
  e->generalized_force.clear();
  for (std::size_t i = 0; i < t_re.generalized_force.size(); ++i)
    e->generalized_force.push_back(cplx(t_re.generalized_force[i], t_im.generalized_force[i]));
  PetscFunctionReturn(0);
}

template <int D>
PetscErrorCode solve_lfd(MPI_Comm comm, const FlowProblem<D> &p, const std::vector<double> &qbar, const LfdOptions &o,
                         bool keep_fields, std::vector<LfdEntry> *out, LfdSummary *summary,
                         const std::function<PetscErrorCode()> &after_setup) {
  const double t_start = MPI_Wtime();
  LfdSystem sys;
  PetscFunctionBeginUser;
  PetscCall(setup_lfd_system<D>(comm, p, qbar, o, &sys, summary, after_setup));
  FrequencySweepSolver &solver = sys.solver;
  const std::size_t nm = sys.modes.size();
  std::vector<Vec> x(nm), b(nm);
  for (std::size_t j = 0; j < nm; ++j) PetscCall(solver.create_vectors(&x[j], &b[j]));

  if (!o.quiet)
    PetscCall(PetscPrintf(comm, "  %8s %-10s %24s %24s %6s %8s %9s %7s %7s\n", "k_red", "mode", "CL (re, im)",
                          "CM (re, im)", "its", "guess", "residual", "sec", "left"));
  const std::size_t total_solves = o.k_red.size() * nm;
  const double t_solves = MPI_Wtime();
  std::vector<SolveStats> st(nm);
  for (std::size_t ik = 0; ik < o.k_red.size(); ++ik) {
    const double k = o.k_red[ik];
    const double omega = p.ref.omega(k, p.flow.mach); // k = ω c_ref/U∞, ω in a∞ per grid length
    PetscCall(solver.set_frequency(omega, int(o.k_red.size() - ik)));
    // the right-hand sides of all modes, then their solves (one preconditioner)
    const double t_freq = MPI_Wtime();
    for (std::size_t j = 0; j < nm; ++j) PetscCall(lfd_right_hand_side(sys, j, 0.0, omega, b[j]));
    PetscCall(solver.solve_modes(int(nm), b.data(), x.data(), st.data()));
    const double solve_share = (MPI_Wtime() - t_freq) / double(nm);
    for (std::size_t j = 0; j < nm; ++j) {
      const double tj = MPI_Wtime();
      LfdEntry e;
      if (keep_fields) {
        std::vector<PetscScalar> xx;
        PetscCall(global_values(x[j], sys.halo.get(), &xx));
        e.field.assign(xx.begin(), xx.end());
      }
      PetscCall(lfd_loads<D>(p, qbar, sys, j, 0.0, omega, x[j], &e));
      e.k_red = k;
      e.linear_iterations = st[j].iterations;
      e.true_residual = st[j].true_residual;
      e.guess_residual = st[j].guess_residual;
      e.preconditioner_built = st[j].preconditioner_built;
      e.reuse_abandoned = st[j].reuse_abandoned;
      e.ilu_fallback = st[j].ilu_fallback;
      e.wall_seconds = solve_share + (MPI_Wtime() - tj);
      if (!o.quiet)
        PetscCall(PetscPrintf(comm, "  %8.4f %-10s (%10.5f, %10.5f) (%10.5f, %10.5f) %6d %8.1e %9.2e %7.3f %6.0fs%s\n", k,
                              e.mode.c_str(), e.CL.real(), e.CL.imag(), e.CM.real(), e.CM.imag(),
                              e.linear_iterations, e.guess_residual, e.true_residual, e.wall_seconds,
                              (MPI_Wtime() - t_solves) / (out->size() + 1) * (total_solves - out->size() - 1),
                              e.preconditioner_built ? " (new PC)" : ""));
      out->push_back(std::move(e));
    }
  }
  for (std::size_t j = 0; j < nm; ++j) {
    PetscCall(VecDestroy(&x[j]));
    PetscCall(VecDestroy(&b[j]));
  }
  summary->seconds_total = MPI_Wtime() - t_start;
  PetscFunctionReturn(0);
}

template PetscErrorCode setup_lfd_system<2>(MPI_Comm, const FlowProblem<2> &, const std::vector<double> &,
                                            const LfdOptions &, LfdSystem *, LfdSummary *,
                                            const std::function<PetscErrorCode()> &);
template PetscErrorCode setup_lfd_system<3>(MPI_Comm, const FlowProblem<3> &, const std::vector<double> &,
                                            const LfdOptions &, LfdSystem *, LfdSummary *,
                                            const std::function<PetscErrorCode()> &);
template PetscErrorCode lfd_loads<2>(const FlowProblem<2> &, const std::vector<double> &, const LfdSystem &,
                                     std::size_t, double, double, Vec, LfdEntry *);
template PetscErrorCode lfd_loads<3>(const FlowProblem<3> &, const std::vector<double> &, const LfdSystem &,
                                     std::size_t, double, double, Vec, LfdEntry *);
template PetscErrorCode solve_lfd<2>(MPI_Comm, const FlowProblem<2> &, const std::vector<double> &, const LfdOptions &,
                                     bool, std::vector<LfdEntry> *, LfdSummary *,
                                     const std::function<PetscErrorCode()> &);
template PetscErrorCode solve_lfd<3>(MPI_Comm, const FlowProblem<3> &, const std::vector<double> &, const LfdOptions &,
                                     bool, std::vector<LfdEntry> *, LfdSummary *,
                                     const std::function<PetscErrorCode()> &);

} // namespace sdeu
