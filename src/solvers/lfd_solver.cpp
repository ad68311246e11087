#include "solvers/lfd_solver.hpp"

#include "jacobian/jacobian_assembly.hpp"
#include "jacobian/motion_sensitivity.hpp"
#include "mesh/mode_kinematics.hpp"
#include "parallel/distributed_problem.hpp"
#include "parallel/wall_reductions.hpp"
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

// The values of x in the global (natural) order on rank 0 (one rank: x's
// own; more than one: gathered there, for the field output that rank 0
// writes, and ordered back from the partition's PETSc order by the halo;
// the other ranks get none)
PetscErrorCode values_on_rank0(Vec x, const Halo *halo, std::vector<PetscScalar> *out) {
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
  VecScatter to_zero;
  Vec all;
  PetscCall(VecScatterCreateToZero(x, &to_zero, &all));
  PetscCall(VecScatterBegin(to_zero, x, all, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(to_zero, x, all, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecGetLocalSize(all, &n));
  PetscCall(VecGetArrayRead(all, &a));
  out->assign(a, a + n);
  PetscCall(VecRestoreArrayRead(all, &a));
  if (halo) halo->to_natural_order(out);
  PetscCall(VecScatterDestroy(&to_zero));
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
    // one rank: p's geometry is compute_geometry(conn, X) (not recomputed);
    // a rank's part holds a subset of the global one, recomputed here as before
    sys->source = motion_sources<D>(pl.conn, pl.scheme, pl.X, ql, sys->dX, size > 1 ? nullptr : &p.geom);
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
  BlockCsr J = flow_matrix_pattern(pl.conn, NV, false, false); // values: allocated by the assembly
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
    J1 = flow_matrix_pattern(pl.conn, NV, true, false);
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
  // the real-shifted factors' bound in ω (given in k_red)
  SweepSolverOptions so = o.solver;
  so.real_below_omega = so.real_below_k > 0.0 ? p.ref.omega(so.real_below_k, p.flow.mach) : -1.0;
  PetscCall(sys->solver.setup(comm, std::move(J), std::move(J1), diag, volume, so, o.pseudo_time,
                              std::move(lump), std::move(vortex), sys->halo));
  PetscCall(PetscLogEventEnd(ev.setup, 0, 0, 0, 0));
  summary->solver = pc_label + sys->solver.description();
  if (size > 1) { // the rank's part stays, for the loads of its wall faces
    auto w = std::make_shared<WallPart<D>>();
    std::vector<std::size_t> global_faces, local_faces;
    for (const auto &pt : sp) global_faces.push_back(pt.face);
    for (const auto &pt : surface_pressure<D, double>(part.conn, part.scheme, part.geom, part.X.data(), q_part.data(),
                                                      part.axes.q_inf))
      local_faces.push_back(pt.face);
    try {
      set_wall_faces<D>(*w, local_faces, part.halo->numbering().face_global, global_faces, sys->gaf);
    } catch (const std::exception &e) {
      SETERRQ(comm, PETSC_ERR_PLIB, "%s", e.what());
    }
    w->problem = std::move(part);
    w->qbar = std::move(q_part);
    sys->wall = std::move(w);
  }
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

namespace {

// The loads' tangents of mode j along q̃ = re + i im (on the cells of p:
// the whole problem, or a rank's part with its ghosts), h and H the GAF
// weights at p's wall faces: L̃ = [∂L/∂q Re q̃ + ∂L/∂x x̃ + ρ ∂L/∂ẋ x̃] +
// i[∂L/∂q Im q̃ + ω ∂L/∂ẋ x̃]; the moment reference point and the virtual
// displacements move with x̃, in phase
template <int D>
void wall_tangents(const FlowProblem<D> &p, const std::vector<double> &qbar, const LfdSystem &sys, const GafWeights &gaf,
                   std::size_t j, double rho, double omega, const std::vector<double> &re, const std::vector<double> &im,
                   LoadTangent<D> *t_re, LoadTangent<D> *t_im) {
  const std::vector<double> &dX = sys.dX.at(j);
  std::vector<double> wx(dX.size()), rx;
  for (std::size_t i = 0; i < wx.size(); ++i) wx[i] = omega * dX[i];
  if (rho != 0.0)
    for (double v : dX) rx.push_back(rho * v);
  *t_re = load_tangent<D>(p.conn, p.scheme, p.axes, p.X, qbar, &re, &dX, rx.empty() ? nullptr : &rx, gaf.h,
                          sys.dref[j].data(), &gaf.H[j]);
  *t_im = load_tangent<D>(p.conn, p.scheme, p.axes, p.X, qbar, &im, nullptr, &wx, gaf.h);
}

} // namespace

template <int D>
PetscErrorCode lfd_loads(const FlowProblem<D> &p, const std::vector<double> &qbar, const LfdSystem &sys,
                         std::size_t j, double rho, double omega, Vec x, LfdEntry *e) {
  constexpr int NV = D + 2;
  LfdEvents ev;
  LoadTangent<D> t_re, t_im;
  const PetscScalar *xa;
  PetscInt n;
  PetscFunctionBeginUser;
  PetscCall(lfd_events(&ev));
  PetscCall(PetscLogEventBegin(ev.loads, 0, 0, 0, 0));
  // one rank: the whole problem; more: the rank's part, q̃ on its owned
  // cells and its ghosts (the wall faces' MUSCL stencils reach one cell in)
  const auto *wall = dynamic_cast<const WallPart<D> *>(sys.wall.get());
  const FlowProblem<D> &pl = wall ? wall->problem : p;
  const std::vector<double> &ql = wall ? wall->qbar : qbar;
  std::vector<PetscScalar> xl(ql.size());
  PetscCall(VecGetLocalSize(x, &n));
  PetscCheck(std::size_t(n) == pl.owned() * NV, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ,
             "lfd_loads: %d local values of q~ for %zu owned unknowns", int(n), pl.owned() * NV);
  PetscCall(VecGetArrayRead(x, &xa));
  std::copy(xa, xa + n, xl.begin());
  PetscCall(VecRestoreArrayRead(x, &xa));
  if (wall) PetscCall(pl.halo->exchange_scalars(xl.data()));
  std::vector<double> re(xl.size()), im(xl.size());
  for (std::size_t i = 0; i < xl.size(); ++i) re[i] = PetscRealPart(xl[i]), im[i] = PetscImaginaryPart(xl[i]);
  try {
    wall_tangents<D>(pl, ql, sys, wall ? wall->gaf : sys.gaf, j, rho, omega, re, im, &t_re, &t_im);
  } catch (const std::exception &ex) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_PLIB, "%s", ex.what());
  }
  e->mode = sys.modes[j].name;
  e->cp.clear();
  e->generalized_force.clear();
  if (wall) {
    // every wall face on one rank: the coefficients and Q (linear in the
    // face loads) summed over the ranks, on every rank; c_p to rank 0
    std::vector<double> mine = {t_re.CL, t_im.CL, t_re.CD, t_im.CD, t_re.CM, t_im.CM}, sum(mine.size());
    for (std::size_t i = 0; i < t_re.generalized_force.size(); ++i)
      mine.push_back(t_re.generalized_force[i]), mine.push_back(t_im.generalized_force[i]);
    sum.resize(mine.size());
    PetscCallMPI(MPI_Allreduce(mine.data(), sum.data(), int(mine.size()), MPI_DOUBLE, MPI_SUM, pl.halo->comm()));
    t_re.CL = sum[0], t_im.CL = sum[1], t_re.CD = sum[2], t_im.CD = sum[3], t_re.CM = sum[4], t_im.CM = sum[5];
    for (std::size_t i = 0; i < t_re.generalized_force.size(); ++i)
      t_re.generalized_force[i] = sum[6 + 2 * i], t_im.generalized_force[i] = sum[7 + 2 * i];
    std::vector<double> rows;
    for (std::size_t f = 0; f < t_re.cp.size(); ++f) rows.push_back(t_re.cp[f]), rows.push_back(t_im.cp[f]);
    PetscCall(gather_face_rows(pl.halo.get(), wall->faces, 2, &rows, 0));
    for (std::size_t f = 0; 2 * f < rows.size(); ++f) e->cp.push_back(cplx(rows[2 * f], rows[2 * f + 1]));
  } else
    for (std::size_t f = 0; f < t_re.cp.size(); ++f) e->cp.push_back(cplx(t_re.cp[f], t_im.cp[f]));
  PetscCall(PetscLogEventEnd(ev.loads, 0, 0, 0, 0));
  e->CL = cplx(t_re.CL, t_im.CL);
  e->CD = cplx(t_re.CD, t_im.CD);
  e->CM = cplx(t_re.CM, t_im.CM);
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
        PetscCall(values_on_rank0(x[j], sys.halo.get(), &xx));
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
      e.real_preconditioner = st[j].real_preconditioner;
      e.real_fallback = st[j].real_fallback;
      e.operator_fallback = st[j].operator_fallback;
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
