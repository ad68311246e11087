// Cost of the grid perturbation (mesh/motion_modes.cpp, -lfd_deformation
// blend) for the pitch mode: on the paper's 2D C-grid (NACA 0012, 180 × 30
// cells) and on a 3D grid of ~200k nodes, that C-grid stacked in 35 spanwise
// layers with the wall on every layer (4.4k wall nodes, about the LANN
// grid's). Prints seconds per call; the same source builds against an older
// sdeu_core to time the method it replaced.
//
//   ./build/bench/bench_core_deformation [layers]
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstdlib>

#include "mesh/grid_factory.hpp"
#include "mesh/motion_modes.hpp"

using namespace sdeu;

namespace {

Grid stacked(const Grid &g2, int layers) {
  Grid g;
  g.dim = 3;
  for (const Block &b2 : g2.blocks) {
    Block b;
    b.resize(b2.ni, b2.nj, layers);
    for (int k = 0; k <= layers; ++k)
      for (int j = 0; j <= b2.nj; ++j)
        for (int i = 0; i <= b2.ni; ++i) {
          b.x[b.node(i, j, k)] = b2.x[b2.node(i, j)];
          b.y[b.node(i, j, k)] = -0.1 * k;
          b.z[b.node(i, j, k)] = b2.y[b2.node(i, j)];
        }
    g.blocks.push_back(b);
  }
  for (const auto &p : g2.patches) {
    BoundaryPatch q = p;
    q.lo = {p.lo[0], 0};
    q.hi = {p.hi[0], layers};
    g.patches.push_back(q);
  }
  return g;
}

double time_perturbation(const Grid &g) {
  const Connectivity conn = build_connectivity(g);
  const std::vector<double> X = gather_coordinates(g);
  const MotionMode m = parse_mode("pitch", 0.5, 0.75);
  // CPU time of this process (the machine is shared: wall time is not the cost)
  const std::clock_t c0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<double> dX = grid_perturbation(conn, X, m, DeformationOptions{});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  double norm = 0.0;
  for (double v : dX) norm += v * v;
  std::printf("  %zu nodes, %zu wall nodes: %.4f s CPU (%.4f s wall), |dX| %.12e\n", conn.nodes, wall_nodes(conn).size(),
              cpu, s, std::sqrt(norm));
  return cpu;
}

} // namespace

int main(int argc, char **argv) {
  const int layers = argc > 1 ? std::atoi(argv[1]) : 35;
  GridSpec spec;
  spec.airfoil = "naca0012";
  spec.ni = 180;
  spec.ni_wake = 20;
  spec.nj = 30;
  spec.farfield = 20;
  spec.wall_spacing = 0.004;
  const Grid g2 = make_grid(spec);
  std::printf("grid_perturbation, pitch, blend:\n 2D paper C-grid\n");
  time_perturbation(g2);
  std::printf(" 3D, %d layers\n", layers);
  time_perturbation(stacked(g2, layers));
  return 0;
}
