// Cost of the spatial discretization per cell: residual evaluation and
// exact Jacobian blocks (the chain rule through the face state with the Roe
// blocks by hand, beside the same with the Roe blocks by AD and the full
// forward AD over the face stencil it replaced), for the 2D path
// for the same grid extruded into one 3D layer and into nk layers (the 3D
// path the LANN wing will take: few symmetry faces per cell), and the
// assembly of the blocks into the block-CSR matrix of the frequency domain
// and the steady preconditioner. Prints microseconds per cell and the
// 3D/2D ratio, measured side by side in one run.
//
//   ./build/bench/bench_core_residual [ni nj [nk]]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "bench_util.hpp"
#include "jacobian/flux_jacobian.hpp"
#include "jacobian/jacobian_csr.hpp"
#include "mesh/grid_factory.hpp"
#include "physics/flow_conditions.hpp"

using namespace sdeu;
using bench::cpu_model;
using bench::seconds_per_call;

namespace {

template <int D> void measure(const Grid &grid, const char *label, double *res_us, double *jac_us, double *csr_us) {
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
  // the chain rule (Roe blocks by hand), the chain rule with the Roe blocks
  // by AD, and the full-AD reference alternately, best of three each
  double tj = 1e30, tr_ad = 1e30, ta = 1e30;
  for (int rep = 0; rep < 3; ++rep) {
    tj = std::min(tj, seconds_per_call([&] { for_each_face_jacobian<D>(conn, s, geo, q.data(), take); }, 0.3));
    tr_ad = std::min(tr_ad, seconds_per_call(
                                [&] { for_each_face_jacobian<D>(conn, s, geo, q.data(), take, RoeBlocks::ByAd); }, 0.3));
    ta = std::min(ta, seconds_per_call([&] { for_each_face_jacobian_full_ad<D>(conn, s, geo, q.data(), take); }, 0.3));
  }
  BlockCsr J = flow_matrix_pattern(conn, D + 2);
  double tc = 1e30;
  for (int rep = 0; rep < 3; ++rep)
    tc = std::min(tc, seconds_per_call([&] { assemble_flow_jacobian<D>(conn, s, geo, q.data(), J); }, 0.3));
  *res_us = 1e6 * tr / conn.cells;
  *jac_us = 1e6 * tj / conn.cells;
  *csr_us = 1e6 * tc / conn.cells;
  std::printf("%-28s %8zu cells %8zu faces   residual %7.3f us/cell   Jacobian blocks %7.3f us/cell"
              "   (Roe blocks by AD %7.3f us/cell, %.2fx; full AD %7.3f us/cell, %.2fx)   assembled into block CSR"
              " %7.3f us/cell%s\n",
              label, conn.cells, conn.faces.size(), *res_us, *jac_us, 1e6 * tr_ad / conn.cells, tr_ad / tj,
              1e6 * ta / conn.cells, ta / tj, *csr_us,
              sink == 12345.678 ? " " : "");
}

} // namespace

int main(int argc, char **argv) {
  GridSpec g;
  g.ni = argc > 2 ? std::atoi(argv[1]) : 180;
  g.nj = argc > 2 ? std::atoi(argv[2]) : 30;
  const int nk = argc > 3 ? std::atoi(argv[3]) : 8;
  std::printf("machine: %s, 1 core\n", cpu_model().c_str());
  const Grid g2 = make_grid(g);
  double r2, j2, c2, r3, j3, c3, rk, jk, ck;
  measure<2>(g2, "2D C-grid (D = 2)", &r2, &j2, &c2);
  measure<3>(extrude_grid(g2, 1.0), "same grid, one 3D layer", &r3, &j3, &c3);
  const std::string label = "same grid, " + std::to_string(nk) + " 3D layers";
  measure<3>(extrude_grid(g2, 1.0, nk), label.c_str(), &rk, &jk, &ck);
  std::printf("3D path / 2D path per cell: residual %.2f, Jacobian %.2f, block CSR %.2f (one layer: both k faces of\n"
              "a cell are symmetry planes); %d layers: %.2f, %.2f, %.2f. 3D has 5 unknowns and 3 face directions\n"
              "per cell instead of 4 and 2.\n",
              r3 / r2, j3 / j2, c3 / c2, nk, rk / r2, jk / j2, ck / c2);
  return 0;
}
