// What the frequency-domain loads of one rank need on more than one rank:
// its part of the flow problem (distributed_problem.hpp: the local
// connectivity, the scheme's per-face data, the halo), the mean state on
// its local cells, its wall faces and the GAF weights there. Every wall
// face is on one rank (its cell is owned there), so the loads, generalized
// forces and c_p of the ranks' wall faces, summed or gathered, are those of
// the whole wall: no rank needs the whole grid's q̃ for them.
#pragma once

#include <map>
#include <memory>
#include <vector>

#include "mesh/mode_kinematics.hpp"
#include "solvers/flow_problem.hpp"

namespace sdeu {

struct WallPartBase {
  virtual ~WallPartBase() = default;
};

template <int D> struct WallPart : WallPartBase {
  FlowProblem<D> problem;         // this rank's part (conn, geom and scheme data local, X replicated)
  std::vector<double> qbar;       // q̄ on the local cells, ghosts included (the wall faces' stencils)
  std::vector<std::size_t> faces; // its wall faces, local ids, in the order of surface_pressure on the part
  GafWeights gaf;                 // h and H of every mode at those faces
};

// The part's wall faces and their GAF weights, taken from the weights of the
// whole wall `global` at `global_faces` (global face ids, the order of the
// global surface_pressure), so the ranks' terms are the serial ones.
template <int D>
void set_wall_faces(WallPart<D> &w, const std::vector<std::size_t> &local_faces, const std::vector<std::size_t> &face_global,
                    const std::vector<std::size_t> &global_faces, const GafWeights &global) {
  std::map<std::size_t, std::size_t> index; // global face id -> position on the whole wall
  for (std::size_t k = 0; k < global_faces.size(); ++k) index[global_faces[k]] = k;
  w.faces = local_faces;
  std::vector<std::size_t> at;
  for (std::size_t f : local_faces) {
    const auto it = index.find(face_global[f]);
    if (it == index.end()) throw std::runtime_error("wall part: a local wall face is not on the whole wall");
    at.push_back(it->second);
  }
  const auto pick = [&](const std::vector<double> &all) {
    std::vector<double> mine;
    for (std::size_t k : at)
      for (int d = 0; d < D; ++d) mine.push_back(all[D * k + d]);
    return mine;
  };
  w.gaf.h.clear();
  w.gaf.H.assign(global.H.size(), {});
  for (const auto &h : global.h) w.gaf.h.push_back(pick(h));
  for (std::size_t j = 0; j < global.H.size(); ++j)
    for (const auto &Hji : global.H[j]) w.gaf.H[j].push_back(pick(Hji));
}

} // namespace sdeu
