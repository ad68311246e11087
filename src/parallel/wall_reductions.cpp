#include "parallel/wall_reductions.hpp"

#include <algorithm>
#include <numeric>

namespace sdeu {

PetscErrorCode gather_face_rows(const Halo *halo, const std::vector<std::size_t> &faces, int width,
                                std::vector<double> *values, int root) {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  if (!halo) PetscFunctionReturn(0);
  const MPI_Comm comm = halo->comm();
  PetscCheck(values->size() == faces.size() * std::size_t(width), comm, PETSC_ERR_ARG_SIZ,
             "gather_face_rows: %zu values for %zu faces of %d", values->size(), faces.size(), width);
  PetscCallMPI(MPI_Comm_size(comm, &size));
  // rows of (global face id, values...): ids below 2^53 are exact in a double
  const int w = width + 1;
  std::vector<double> mine;
  mine.reserve(faces.size() * std::size_t(w));
  for (std::size_t k = 0; k < faces.size(); ++k) {
    mine.push_back(double(halo->numbering().face_global[faces[k]]));
    for (int m = 0; m < width; ++m) mine.push_back((*values)[std::size_t(width) * k + std::size_t(m)]);
  }
  const std::size_t ranks = static_cast<std::size_t>(size);
  std::vector<int> counts(ranks), offsets(ranks, 0);
  const int n = int(mine.size());
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (root < 0) PetscCallMPI(MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm));
  else PetscCallMPI(MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm));
  std::partial_sum(counts.begin(), counts.end() - 1, offsets.begin() + 1);
  std::vector<double> all(root < 0 || rank == root ? std::size_t(offsets.back() + counts.back()) : 0);
  if (root < 0)
    PetscCallMPI(MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, comm));
  else
    PetscCallMPI(MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, root, comm));
  const std::size_t rows = all.size() / std::size_t(w);
  std::vector<std::size_t> order(rows);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return all[w * a] < all[w * b]; });
  values->resize(rows * std::size_t(width));
  for (std::size_t r = 0; r < rows; ++r)
    for (int m = 0; m < width; ++m) (*values)[std::size_t(width) * r + std::size_t(m)] = all[w * order[r] + 1 + std::size_t(m)];
  PetscFunctionReturn(0);
}

} // namespace sdeu
