// The flow conditions and scheme options of a case, and the Scheme they give
// on a grid. Angles in degrees here, radians inside the kernels.
#pragma once

#include <cmath>

#include "physics/residual.hpp"

namespace sdeu {

struct FlowSpec {
  double mach = 0.5;
  double alpha_deg = 0.0;
  double gamma = 1.4;
  double moment_axis = 0.25; // x/c of the moment reference point
  double entropy_fix = 0.05; // δ1 of Eq. 16
  int muscl_order = 2;
  double limiter_k = 1.0;
  bool farfield_vortex = false;
};

inline double degrees_to_radians(double deg) { return deg * M_PI / 180.0; }

template <int D> Scheme<D> make_scheme(const FlowSpec &f, const Connectivity &conn, const std::vector<double> &volume) {
  Scheme<D> s;
  s.gas.gamma = f.gamma;
  s.roe.entropy_fix = f.entropy_fix;
  s.muscl.order = f.muscl_order == 1 ? Reconstruction::FirstOrder : Reconstruction::Muscl;
  s.muscl.limiter_k = f.limiter_k;
  s.q_inf = free_stream_state<D>(f.mach, degrees_to_radians(f.alpha_deg), 0.0, s.gas);
  set_limiter_scale<D>(s, conn, volume);
  return s;
}

} // namespace sdeu
