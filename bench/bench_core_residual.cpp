// Cost of the spatial discretization per cell: residual evaluation and
// exact Jacobian blocks (the chain rule through the face state, beside the
// full forward AD over the face stencil it replaced), for the 2D path
// and for the same grid extruded into one 3D layer (the 3D path the LANN
// wing will take). Prints microseconds per cell and the 3D/2D ratio,
// measured side by side in one run.
//
//   ./build/bench/bench_core_residual [ni nj]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "jacobian/flux_jacobian.hpp"
#include "mesh/grid_factory.hpp"
#include "physics/flow_conditions.hpp"

using namespace sdeu;

namespace {

template <class F> double seconds_per_call(F &&f, double min_seconds = 0.5) {
  int n = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double t = 0.0;
  do {
    f();
    ++n;
    t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } while (t < min_seconds);
  return t / n;
}

template <int D> void measure(const Grid &grid, const char *label, double *res_us, double *jac_us) {
  FlowSpec f;
  f.mach = 0.8;
  f.alpha_deg = 1.25;
  const Connectivity conn = build_connectivity(grid);
  const auto X = gather_coordinates(grid);
  const auto geo = compute_geometry(conn, X.data());
  const Scheme<D> s = make_scheme<D>(f, conn, X);
  std::vector<double> q = uniform_state<D>(conn, s.q_inf), R(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] *= 1.0 + 1e-3 * std::sin(0.37 * i); // not uniform
  double sink = 0.0;
  const double tr = seconds_per_call([&] { residual<D>(conn, s, geo, q.data(), R.data()); sink += R[0]; });
  auto take = [&](std::size_t, const FaceJacobian<D> &J) { sink += J.dF[1](0, 0); };
  // the chain rule and the full-AD reference alternately, best of three each
  double tj = 1e30, ta = 1e30;
  for (int rep = 0; rep < 3; ++rep) {
    tj = std::min(tj, seconds_per_call([&] { for_each_face_jacobian<D>(conn, s, geo, q.data(), take); }, 0.3));
    ta = std::min(ta, seconds_per_call([&] { for_each_face_jacobian_full_ad<D>(conn, s, geo, q.data(), take); }, 0.3));
  }
  *res_us = 1e6 * tr / conn.cells;
  *jac_us = 1e6 * tj / conn.cells;
  std::printf("%-28s %8zu cells %8zu faces   residual %7.3f us/cell   Jacobian blocks %7.3f us/cell"
              "   (full AD %7.3f us/cell, %.2fx)%s\n",
              label, conn.cells, conn.faces.size(), *res_us, *jac_us, 1e6 * ta / conn.cells, ta / tj,
              sink == 12345.678 ? " " : "");
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

} // namespace

int main(int argc, char **argv) {
  GridSpec g;
  g.ni = argc > 2 ? std::atoi(argv[1]) : 180;
  g.nj = argc > 2 ? std::atoi(argv[2]) : 30;
  std::printf("machine: %s, 1 core\n", cpu_model().c_str());
  const Grid g2 = make_grid(g);
  const Grid g3 = extrude_grid(g2, 1.0);
  double r2, j2, r3, j3;
  measure<2>(g2, "2D C-grid (D = 2)", &r2, &j2);
  measure<3>(g3, "same grid, one 3D layer", &r3, &j3);
  std::printf("3D path / 2D path per cell: residual %.2f, Jacobian %.2f (3D has 5 unknowns and 3 face\n"
              "directions per cell instead of 4 and 2; the k faces of the layer are symmetry planes)\n",
              r3 / r2, j3 / j2);
  return 0;
}
