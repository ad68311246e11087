#include "parallel/halo.hpp"

#include <algorithm>

namespace sdeu {

PetscErrorCode Halo::create(MPI_Comm comm, int nv, std::size_t global_cells, LocalNumbering num,
                            std::shared_ptr<const Halo> *out) {
  PetscFunctionBeginUser;
  std::shared_ptr<Halo> h(new Halo());
  h->comm_ = comm;
  h->nv_ = nv;
  h->global_cells_ = global_cells;
  h->num_ = std::move(num);
  const std::size_t ng = h->num_.ghosts();
  PetscCall(VecCreateMPI(comm, PetscInt(h->num_.owned) * nv, PetscInt(global_cells) * nv, &h->owned_));
  PetscCall(VecCreateSeq(PETSC_COMM_SELF, PetscInt(ng) * nv, &h->ghosts_));
  std::vector<PetscInt> ids(h->num_.cell_petsc.begin() + long(h->num_.owned), h->num_.cell_petsc.end());
  IS is;
  PetscCall(ISCreateBlock(PETSC_COMM_SELF, nv, PetscInt(ng), ids.data(), PETSC_COPY_VALUES, &is));
  PetscCall(VecScatterCreate(h->owned_, is, h->ghosts_, nullptr, &h->to_ghosts_));
  PetscCall(ISDestroy(&is));
  *out = std::move(h);
  PetscFunctionReturn(0);
}

Halo::~Halo() {
  VecScatterDestroy(&to_ghosts_);
  VecScatterDestroy(&to_all_);
  VecDestroy(&owned_);
  VecDestroy(&ghosts_);
  VecDestroy(&all_);
}

PetscErrorCode Halo::fill_owned(const double *q) const {
  PetscScalar *a;
  PetscFunctionBeginUser;
  PetscCall(VecGetArray(owned_, &a));
  for (std::size_t i = 0; i < num_.owned * nv_; ++i) a[i] = q[i];
  PetscCall(VecRestoreArray(owned_, &a));
  PetscFunctionReturn(0);
}

PetscErrorCode Halo::exchange(double *q) const {
  const PetscScalar *g;
  PetscFunctionBeginUser;
  PetscCall(fill_owned(q));
  PetscCall(VecScatterBegin(to_ghosts_, owned_, ghosts_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(to_ghosts_, owned_, ghosts_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecGetArrayRead(ghosts_, &g));
  double *qg = q + num_.owned * nv_;
  for (std::size_t i = 0; i < num_.ghosts() * nv_; ++i) qg[i] = PetscRealPart(g[i]);
  PetscCall(VecRestoreArrayRead(ghosts_, &g));
  PetscFunctionReturn(0);
}

PetscErrorCode Halo::exchange_scalars(PetscScalar *q) const {
  PetscScalar *a;
  const PetscScalar *g;
  PetscFunctionBeginUser;
  PetscCall(VecGetArrayWrite(owned_, &a));
  std::copy(q, q + num_.owned * nv_, a);
  PetscCall(VecRestoreArrayWrite(owned_, &a));
  PetscCall(VecScatterBegin(to_ghosts_, owned_, ghosts_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(to_ghosts_, owned_, ghosts_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecGetArrayRead(ghosts_, &g));
  std::copy(g, g + num_.ghosts() * nv_, q + num_.owned * nv_);
  PetscCall(VecRestoreArrayRead(ghosts_, &g));
  PetscFunctionReturn(0);
}

PetscErrorCode Halo::add_ghosts_to_owners(double *v) const {
  PetscScalar *g;
  const PetscScalar *a;
  PetscFunctionBeginUser;
  PetscCall(fill_owned(v));
  PetscCall(VecGetArray(ghosts_, &g));
  const double *vg = v + num_.owned * nv_;
  for (std::size_t i = 0; i < num_.ghosts() * nv_; ++i) g[i] = vg[i];
  PetscCall(VecRestoreArray(ghosts_, &g));
  PetscCall(VecScatterBegin(to_ghosts_, ghosts_, owned_, ADD_VALUES, SCATTER_REVERSE));
  PetscCall(VecScatterEnd(to_ghosts_, ghosts_, owned_, ADD_VALUES, SCATTER_REVERSE));
  PetscCall(VecGetArrayRead(owned_, &a));
  for (std::size_t i = 0; i < num_.owned * nv_; ++i) v[i] = PetscRealPart(a[i]);
  PetscCall(VecRestoreArrayRead(owned_, &a));
  PetscFunctionReturn(0);
}

PetscErrorCode Halo::gather_all(const double *q, std::vector<double> *global) const {
  const PetscScalar *a;
  PetscFunctionBeginUser;
  // created at the first gather: a run that gathers nothing (lfd) never
  // holds a whole-grid vector
  if (!to_all_) PetscCall(VecScatterCreateToAll(owned_, &to_all_, &all_));
  PetscCall(fill_owned(q));
  PetscCall(VecScatterBegin(to_all_, owned_, all_, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(to_all_, owned_, all_, INSERT_VALUES, SCATTER_FORWARD));
  global->resize(global_cells_ * nv_);
  PetscCall(VecGetArrayRead(all_, &a));
  const std::vector<int> &natural = num_.natural_of_petsc; // the PETSc order back to the natural one
  if (natural.empty())
    for (std::size_t i = 0; i < global->size(); ++i) (*global)[i] = PetscRealPart(a[i]);
  else
    for (std::size_t c = 0; c < global_cells_; ++c)
      for (int m = 0; m < nv_; ++m) (*global)[std::size_t(nv_) * natural[c] + m] = PetscRealPart(a[nv_ * c + m]);
  PetscCall(VecRestoreArrayRead(all_, &a));
  PetscFunctionReturn(0);
}

void Halo::to_natural_order(std::vector<PetscScalar> *v) const {
  const std::vector<int> &natural = num_.natural_of_petsc;
  if (natural.empty()) return;
  const std::size_t per = v->size() / global_cells_;
  std::vector<PetscScalar> out(v->size());
  for (std::size_t c = 0; c < global_cells_; ++c)
    std::copy_n(v->begin() + long(c * per), per, out.begin() + long(std::size_t(natural[c]) * per));
  v->swap(out);
}

std::vector<double> Halo::local_part(const std::vector<double> &global) const {
  std::vector<double> q(num_.cell_global.size() * nv_);
  for (std::size_t c = 0; c < num_.cell_global.size(); ++c)
    for (int m = 0; m < nv_; ++m) q[nv_ * c + m] = global[std::size_t(nv_) * num_.cell_global[c] + m];
  return q;
}

namespace {
template <class T> T reduce(T x, MPI_Datatype type, MPI_Op op, MPI_Comm comm) {
  T s{};
  MPI_Allreduce(&x, &s, 1, type, op, comm);
  return s;
}
} // namespace

double Halo::sum(double x) const { return reduce(x, MPI_DOUBLE, MPI_SUM, comm_); }
double Halo::max(double x) const { return reduce(x, MPI_DOUBLE, MPI_MAX, comm_); }
long Halo::min(long x) const { return reduce(x, MPI_LONG, MPI_MIN, comm_); }
bool Halo::all(bool x) const { return reduce(x ? 1 : 0, MPI_INT, MPI_LAND, comm_) != 0; }

} // namespace sdeu
