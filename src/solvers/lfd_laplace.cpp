// Q(κ) and ∂Q/∂κ of lfd_laplace.hpp.
#include "solvers/lfd_laplace.hpp"

namespace sdeu {

template <int D> LaplaceGaf<D>::~LaplaceGaf() {
  for (auto *v : {&x_, &b_, &dx_, &db_})
    for (Vec &x : *v) VecDestroy(&x);
}

template <int D>
PetscErrorCode LaplaceGaf<D>::setup(MPI_Comm comm, const FlowProblem<D> &p, const std::vector<double> &qbar,
                                    const LfdOptions &o) {
  LfdSummary summary;
  PetscFunctionBeginUser;
  comm_ = comm, p_ = &p, qbar_ = &qbar;
  PetscCall(setup_lfd_system<D>(comm, p, qbar, o, &sys_, &summary));
  const std::size_t nm = sys_.modes.size();
  x_.resize(nm), b_.resize(nm), dx_.resize(nm), db_.resize(nm);
  for (std::size_t j = 0; j < nm; ++j) {
    PetscCall(sys_.solver.create_vectors(&x_[j], &b_[j]));
    PetscCall(sys_.solver.create_vectors(&dx_[j], &db_[j]));
  }
  // the loads at q̃ = 0 and s = 0: the part of Q that does not depend on s
  PetscCall(VecSet(dx_[0], 0.0));
  static_part_.resize(nm);
  for (std::size_t j = 0; j < nm; ++j) PetscCall(lfd_loads<D>(p, qbar, sys_, j, 0.0, 0.0, dx_[0], &static_part_[j]));
  PetscFunctionReturn(0);
}

template <int D> PetscErrorCode LaplaceGaf<D>::solve(std::vector<Vec> &b, std::vector<Vec> &x) {
  std::vector<SolveStats> st(b.size());
  PetscFunctionBeginUser;
  PetscCall(sys_.solver.solve_modes(int(b.size()), b.data(), x.data(), st.data()));
  stats_.solves += int(b.size());
  stats_.iterations += st[0].iterations;
  for (const auto &s : st) stats_.preconditioners += s.preconditioner_built ? 1 : 0;
  PetscFunctionReturn(0);
}

template <int D> PetscErrorCode LaplaceGaf<D>::evaluate(cplx kappa, Eigen::MatrixXcd *Q, Eigen::MatrixXcd *dQ) {
  const double t0 = MPI_Wtime();
  PetscFunctionBeginUser;
  PetscCheck(p_, PETSC_COMM_SELF, PETSC_ERR_ORDER, "LaplaceGaf::evaluate before setup");
  const std::size_t nm = sys_.modes.size();
  const FlowProblem<D> &p = *p_;
  // s in the solver's units (a∞ per grid length): s = κ U∞/c_ref, as ω = k U∞/c_ref
  const double scale = p.ref.omega(1.0, p.flow.mach);
  const double rho = scale * kappa.real(), omega = scale * kappa.imag();
  PetscCall(sys_.solver.set_shift(rho, omega));
  for (std::size_t j = 0; j < nm; ++j) PetscCall(lfd_right_hand_side(sys_, j, rho, omega, b_[j]));
  PetscCall(solve(b_, x_));
  Q->resize(nm, nm);
  LfdEntry e;
  for (std::size_t j = 0; j < nm; ++j) {
    PetscCall(lfd_loads<D>(p, *qbar_, sys_, j, rho, omega, x_[j], &e));
    for (std::size_t i = 0; i < nm; ++i) (*Q)(i, j) = e.generalized_force[i];
  }
  if (dQ) {
    // b1 − V w: b1 = rhs(s = 1) − rhs(s = 0)
    // on more than one rank the vectors hold this rank's owned cells, the
    // local cells [0, owned) (their global ids: the numbering's cell_global)
    const std::vector<double> &vol = p.geom.volume;
    const std::size_t nv = D + 2;
    const std::size_t owned = sys_.halo ? sys_.halo->owned() : vol.size();
    const auto global = [&](std::size_t c) {
      return sys_.halo ? std::size_t(sys_.halo->numbering().cell_global[c]) : c;
    };
    for (std::size_t j = 0; j < nm; ++j) {
      PetscCall(lfd_right_hand_side(sys_, j, 1.0, 0.0, db_[j]));
      PetscCall(lfd_right_hand_side(sys_, j, 0.0, 0.0, dx_[j]));
      PetscCall(VecAXPY(db_[j], -1.0, dx_[j]));
      PetscScalar *bb;
      const PetscScalar *ww;
      PetscCall(VecGetArray(db_[j], &bb));
      PetscCall(VecGetArrayRead(x_[j], &ww));
      for (std::size_t c = 0; c < owned; ++c)
        for (std::size_t m = 0; m < nv; ++m) bb[nv * c + m] -= vol[global(c)] * ww[nv * c + m];
      PetscCall(VecRestoreArrayRead(x_[j], &ww));
      PetscCall(VecRestoreArray(db_[j], &bb));
    }
    PetscCall(solve(db_, dx_));
    // ∂Q/∂s = ∂L/∂q ∂w/∂s + ∂L/∂ẋ·x̃ = L(∂w/∂s; s = 1) − L(0; s = 0), L the
    // loads of lfd_loads (affine in q̃ and in s)
    dQ->resize(nm, nm);
    for (std::size_t j = 0; j < nm; ++j) {
      PetscCall(lfd_loads<D>(p, *qbar_, sys_, j, 1.0, 0.0, dx_[j], &e));
      for (std::size_t i = 0; i < nm; ++i)
        (*dQ)(i, j) = scale * (e.generalized_force[i] - static_part_[j].generalized_force[i]);
    }
  }
  ++stats_.evaluations;
  stats_.seconds += MPI_Wtime() - t0;
  PetscFunctionReturn(0);
}

template class LaplaceGaf<2>;
template class LaplaceGaf<3>;

} // namespace sdeu
