// Wall-face quantities of a rank's part of a flow problem
// (distributed_problem.hpp) combined over the ranks: the loads, summed, and
// per-face values, gathered into the global face order. A wall face is on
// exactly one rank (its only cell is owned there: partition.hpp), so the
// sums and the gathers count every face once. On one rank (no halo) both are
// the serial computation unchanged.
#pragma once

#include <cstddef>
#include <vector>

#include "parallel/halo.hpp"
#include "physics/loads.hpp"
#include "solvers/flow_problem.hpp"

namespace sdeu {

// integrate_loads on the rank's wall faces, summed over the ranks (the
// coefficients are linear in the face forces and moments: the sum of the
// ranks' coefficients is the coefficient of the summed forces).
template <int D>
Loads<double> loads_over_ranks(const FlowProblem<D> &p, const Geometry<double> &g, const double *X, const double *q,
                               const LoadAxes &axes) {
  Loads<double> L = integrate_loads<D, double>(p.conn, p.scheme, g, X, q, axes);
  if (p.halo) L = {p.halo->sum(L.CL), p.halo->sum(L.CD), p.halo->sum(L.CM)};
  return L;
}

// `values`: `width` numbers per local face of `faces` (local face ids);
// on return, the rows of every rank's faces in the global face order, on
// every rank (root < 0) or on rank `root` only (the others: empty; what
// only rank 0 writes need not be on every rank). No halo: values unchanged.
PetscErrorCode gather_face_rows(const Halo *halo, const std::vector<std::size_t> &faces, int width,
                                std::vector<double> *values, int root = -1);

} // namespace sdeu
