// The communication of one rank's part of a distributed flow problem
// (mesh/partition.hpp): the ghost exchange of cell arrays, the gather of a
// distributed array into the global one, and the sums over ranks that norms,
// loads and step controls need. Ghost values are copies of their owners'
// values, bit for bit, so every rank evaluates the same arithmetic on them.
//
// The exchange goes through a PETSc VecScatter from the owned parts (a
// distributed Vec in the PETSc numbering, mesh/partition.hpp) to a sequential Vec of the ghost
// cells; arrays stay plain std::vector<double> of local cells × nv as the
// face loops want them.
#pragma once

#include <petscvec.h>

#include <memory>
#include <vector>

#include "mesh/partition.hpp"

namespace sdeu {

class Halo {
public:
  static PetscErrorCode create(MPI_Comm comm, int nv, std::size_t global_cells, LocalNumbering numbering,
                               std::shared_ptr<const Halo> *out);
  Halo(const Halo &) = delete;
  Halo &operator=(const Halo &) = delete;
  ~Halo();

  MPI_Comm comm() const { return comm_; }
  std::size_t owned() const { return num_.owned; }
  std::size_t global_cells() const { return global_cells_; }
  const LocalNumbering &numbering() const { return num_; }

  // q: local cells × nv; its ghost entries get their owners' values.
  PetscErrorCode exchange(double *q) const;
  // The reverse: v's ghost entries are added to their owners' entries
  // (v's owned part is then complete; its ghost part is left as it was).
  PetscErrorCode add_ghosts_to_owners(double *v) const;
  // The same for PETSc scalars (complex in sdeu-complex: the frequency
  // domain's q̃), local cells × nv: the ghosts get their owners' values.
  PetscErrorCode exchange_scalars(PetscScalar *q) const;
  // The owned parts of every rank in the natural order, on every rank
  // (output and input gathers: not scalable, see README).
  PetscErrorCode gather_all(const double *q, std::vector<double> *global) const;
  // Whether this rank holds a whole-grid vector (made by the first gather_all).
  bool holds_global_vector() const { return all_ != nullptr; }
  // A gathered array of PETSc scalars (every cell's values, any number per
  // cell) from the PETSc order (a VecScatterCreateToAll) into the natural one.
  void to_natural_order(std::vector<PetscScalar> *gathered) const;
  // The local cells' entries of a global array in natural order (no communication).
  std::vector<double> local_part(const std::vector<double> &global) const;

  double sum(double x) const;
  double max(double x) const;
  long min(long x) const;
  bool all(bool x) const;

private:
  Halo() = default;
  MPI_Comm comm_ = MPI_COMM_NULL;
  int nv_ = 0;
  std::size_t global_cells_ = 0;
  LocalNumbering num_;
  Vec owned_ = nullptr, ghosts_ = nullptr;
  VecScatter to_ghosts_ = nullptr;
  mutable Vec all_ = nullptr; // made by the first gather_all
  mutable VecScatter to_all_ = nullptr;
  PetscErrorCode fill_owned(const double *q) const;
};

} // namespace sdeu
