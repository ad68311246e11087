// One rank's part of a flow problem (mesh/partition.hpp): the local
// connectivity, the subsets of the global geometry and of the scheme's
// per-face data (the limiter's ε, the far-field vortex's influence), and
// the halo that exchanges the ghost cells. Every rank builds the global
// problem first (grid, connectivity and coordinates are replicated: cheap,
// but not scalable, see README), then its part.
#pragma once

#include "jacobian/vortex_coupling.hpp"
#include "parallel/halo.hpp"
#include "parallel/partition_options.hpp"
#include "solvers/flow_problem.hpp"

namespace sdeu {

template <int D> PetscErrorCode distribute_problem(MPI_Comm comm, const FlowProblem<D> &g, FlowProblem<D> *l) {
  PetscMPIInt rank, size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  LocalNumbering num;
  PartitionCut cut;
  PetscCall(partition_cut_from_options(comm, g.conn, &cut));
  l->conn = local_connectivity(g.conn, partition_cells(g.conn, size, cut), rank, &num);
  l->X = g.X;
  l->geom.area.clear();
  l->geom.grid_flux.clear();
  l->geom.volume.clear();
  l->scheme = g.scheme;
  l->scheme.limiter_eps.clear();
  l->scheme.vortex.influence.clear();
  for (std::size_t fi : num.face_global) {
    l->geom.area.push_back(g.geom.area[fi]);
    l->geom.grid_flux.push_back(g.geom.grid_flux[fi]);
    l->scheme.limiter_eps.push_back(g.scheme.limiter_eps[fi]);
    if (!g.scheme.vortex.influence.empty()) l->scheme.vortex.influence.push_back(g.scheme.vortex.influence[fi]);
  }
  for (int c : num.cell_global) l->geom.volume.push_back(g.geom.volume[std::size_t(c)]);
  l->flow = g.flow;
  l->ref = g.ref;
  l->axes = g.axes;
  l->ghost_cells = num.ghosts();
  PetscCall(Halo::create(comm, D + 2, g.conn.cells, std::move(num), &l->halo));
  if (l->scheme.vortex.on) l->scheme.vortex.sum_over_ranks = [h = l->halo](double x) { return h->sum(x); };
  PetscFunctionReturn(0);
}

// The far-field vortex's rank-one term u wᵀ (vortex_coupling.hpp) of a
// rank's part, on its owned rows: u lives on owned far-field cells already;
// w of a ghost (the LL of a wall face whose L is owned) is added to its owner's.
template <int D> PetscErrorCode owned_rank_one(const FlowProblem<D> &p, RankOneTerm *t) {
  PetscFunctionBeginUser;
  if (!p.halo || t->empty()) PetscFunctionReturn(0);
  PetscCall(p.halo->add_ghosts_to_owners(t->w.data()));
  t->u.resize(p.owned() * (D + 2));
  t->w.resize(p.owned() * (D + 2));
  PetscFunctionReturn(0);
}

// Sums and checks over the ranks of a problem (itself on one rank).
template <int D> double sum_over_ranks(const FlowProblem<D> &p, double x) { return p.halo ? p.halo->sum(x) : x; }
template <int D> double max_over_ranks(const FlowProblem<D> &p, double x) { return p.halo ? p.halo->max(x) : x; }
template <int D> bool all_ranks(const FlowProblem<D> &p, bool x) { return p.halo ? p.halo->all(x) : x; }
// The global (natural) id of a local cell.
template <int D> long global_cell(const FlowProblem<D> &p, long c) {
  return p.halo && c >= 0 ? long(p.halo->numbering().cell_global[std::size_t(c)]) : c;
}

} // namespace sdeu
