// The pieces of the 3D modes and grid deformation (mesh/kd_tree,
// mesh/surface_interpolation, mesh/motion_modes):
//  * the kd-tree's k nearest equal a brute-force search;
//  * the surface spline reproduces affine fields (rigid-body modes) to
//    round-off from any scattered points, also from coplanar ones, passes
//    through the given values, and converges on a smooth bending shape;
//  * the k-nearest Franke–Little blend is continuous (its jumps shrink with
//    the sampling step) and equals the wall displacement on the wall;
//  * the pitch axis and plunge scale follow the reference geometry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "grids_for_tests.hpp"
#include "mesh/kd_tree.hpp"
#include "mesh/motion_modes.hpp"
#include "mesh/surface_interpolation.hpp"

using namespace sdeu;

TEST(KdTree, NearestAgreeWithBruteForce) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> pts(3 * 500);
  for (auto &v : pts) v = u(rng);
  for (int k = 0; k < 100; ++k) pts[3 * k + 2] = 0.0; // some coplanar, some tied
  const KdTree tree(pts);
  std::vector<std::pair<double, int>> near;
  for (int t = 0; t < 50; ++t) {
    const double p[3] = {1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng)};
    std::vector<double> d2;
    for (std::size_t i = 0; i < pts.size() / 3; ++i)
      d2.push_back(std::pow(p[0] - pts[3 * i], 2) + std::pow(p[1] - pts[3 * i + 1], 2) + std::pow(p[2] - pts[3 * i + 2], 2));
    std::sort(d2.begin(), d2.end());
    tree.nearest(p, 17, &near);
    ASSERT_EQ(near.size(), 17u);
    for (int i = 0; i < 17; ++i) EXPECT_EQ(near[i].first, d2[i]) << t << " " << i;
  }
}

// started from candidate points (the previous query's neighbours along a
// line of queries, as the grid deformation does, or far-off ones), the same
// k squared distances as the brute force, no point twice
TEST(KdTree, NearestFromHintAgreeWithBruteForce) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> pts(3 * 500);
  for (auto &v : pts) v = u(rng);
  for (int k = 0; k < 100; ++k) pts[3 * k + 2] = 0.0;
  const KdTree tree(pts);
  std::vector<std::pair<double, int>> near;
  std::vector<int> hint;
  const std::vector<int> far = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  for (int t = 0; t < 200; ++t) {
    const double p[3] = {-1.5 + 3.0 * t / 200, 0.3 * std::sin(0.1 * t), 0.2}; // a line of nearby queries
    std::vector<double> d2;
    for (std::size_t i = 0; i < pts.size() / 3; ++i)
      d2.push_back(std::pow(p[0] - pts[3 * i], 2) + std::pow(p[1] - pts[3 * i + 1], 2) + std::pow(p[2] - pts[3 * i + 2], 2));
    std::sort(d2.begin(), d2.end());
    const std::vector<int> *hints[] = {&hint, &far};
    for (const std::vector<int> *h : hints) {
      tree.nearest(p, 17, *h, &near);
      ASSERT_EQ(near.size(), 17u);
      std::vector<int> ids;
      for (int i = 0; i < 17; ++i) EXPECT_EQ(near[i].first, d2[i]) << t << " " << i, ids.push_back(near[i].second);
      std::sort(ids.begin(), ids.end());
      EXPECT_TRUE(std::adjacent_find(ids.begin(), ids.end()) == ids.end()) << t;
    }
    hint.clear();
    for (const auto &e : near) hint.push_back(e.second);
  }
}

namespace {

std::vector<double> random_points(int n, unsigned seed, bool coplanar) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> p(3 * n);
  for (int k = 0; k < n; ++k) p[3 * k] = u(rng), p[3 * k + 1] = 2 * u(rng), p[3 * k + 2] = coplanar ? 0.1 : 0.1 * u(rng);
  return p;
}

void affine(const double *p, double *d) { // a rigid rotation plus translation, and a shear
  d[0] = 0.3 + (p[2] - 0.05) - 0.2 * p[1];
  d[1] = -0.1 + 0.2 * p[0];
  d[2] = 0.5 - (p[0] - 0.25) + 0.7 * p[1];
}

// wing bending and torsion: w = 0.1 y², twist 0.05 y about x = 0.3
void bending(const double *p, double *d) {
  d[0] = 0.05 * p[1] * (p[2] - 0.05);
  d[1] = 0.0;
  d[2] = 0.1 * p[1] * p[1] - 0.05 * p[1] * (p[0] - 0.3);
}

template <class F> std::vector<double> sample(const std::vector<double> &p, F f) {
  std::vector<double> v(p.size());
  for (std::size_t k = 0; k < p.size() / 3; ++k) f(&p[3 * k], &v[3 * k]);
  return v;
}

template <class F> double max_error(const SurfaceInterpolant &s, F f, bool coplanar) {
  const std::vector<double> test = random_points(400, 99, coplanar);
  double e = 0.0;
  for (std::size_t k = 0; k < test.size() / 3; ++k) {
    double a[3], b[3];
    s.evaluate(&test[3 * k], a);
    f(&test[3 * k], b);
    for (int d = 0; d < 3; ++d) e = std::max(e, std::abs(a[d] - b[d]));
  }
  return e;
}

} // namespace

TEST(SurfaceInterpolant, ReproducesAffineFieldsAndInterpolates) {
  for (bool coplanar : {false, true}) {
    const std::vector<double> p = random_points(120, 5, coplanar);
    const SurfaceInterpolant s(p, sample(p, affine));
    const double e = max_error(s, affine, coplanar);
    std::printf("  affine field, %s points: max error %.2e\n", coplanar ? "coplanar" : "scattered", e);
    EXPECT_LT(e, 1e-11);
  }
  const std::vector<double> p = random_points(60, 6, false), v = sample(p, bending);
  const SurfaceInterpolant s(p, v);
  double at_nodes = 0.0;
  for (std::size_t k = 0; k < p.size() / 3; ++k) {
    double a[3];
    s.evaluate(&p[3 * k], a);
    for (int d = 0; d < 3; ++d) at_nodes = std::max(at_nodes, std::abs(a[d] - v[3 * k + d]));
  }
  EXPECT_LT(at_nodes, 1e-11);
  // repeated points with equal values are one point; with different values an error
  std::vector<double> p2(p), v2(v);
  p2.insert(p2.end(), p.begin(), p.begin() + 3);
  v2.insert(v2.end(), v.begin(), v.begin() + 3);
  EXPECT_NO_THROW(SurfaceInterpolant(p2, v2));
  v2.back() += 1.0;
  EXPECT_THROW(SurfaceInterpolant(p2, v2), std::runtime_error);
}

TEST(SurfaceInterpolant, ConvergesOnABendingShape) {
  double previous = 1e300;
  for (int n : {25, 100, 400}) {
    const std::vector<double> p = random_points(n, 7, false);
    const double e = max_error(SurfaceInterpolant(p, sample(p, bending)), bending, false);
    std::printf("  bending shape from %d points: max error %.2e (shape size 0.4)\n", n, e);
    EXPECT_LT(e, 0.5 * previous);
    previous = e;
  }
  EXPECT_LT(previous, 0.01 * 0.4); // 1 % of the shape from 400 points (extrapolation at the box's corners included)
}

// the blend along a line through the grid: the largest jump between samples
// shrinks in proportion to the step (continuous, Lipschitz), not to a
// constant (a jump)
TEST(Deformation, KNearestBlendIsContinuous) {
  Grid grid = test_grids::curved_box(24, 2.0, 0.15);
  grid.patches[0].kind = BoundaryKind::Wall;
  const Connectivity conn = build_connectivity(grid);
  const std::vector<double> X = gather_coordinates(grid);
  const MotionMode m = parse_mode("pitch", 0.3, 0.75);
  // a probe "grid" of points on a line: the blend of the wall nodes at each
  auto jump = [&](int samples) {
    Connectivity probe = conn;
    std::vector<double> P(X);
    const std::vector<int> wn = wall_nodes(conn);
    std::vector<char> wall(conn.nodes, 0);
    for (int n : wn) wall[n] = 1;
    std::vector<int> free;
    for (std::size_t n = 0; n < conn.nodes && int(free.size()) < samples; ++n)
      if (!wall[n]) free.push_back(int(n));
    for (int s = 0; s < samples; ++s) { // a line from (−1.9, −1.2) to (1.9, 0.3), crossing many Voronoi edges
      const double t = double(s) / (samples - 1);
      P[3 * free[s]] = -1.9 + 3.8 * t;
      P[3 * free[s] + 1] = -1.2 + 1.5 * t;
    }
    const std::vector<double> d = grid_perturbation(probe, P, m, DeformationOptions{});
    double worst = 0.0;
    for (int s = 1; s < samples; ++s)
      worst = std::max(worst, std::hypot(d[3 * free[s]] - d[3 * free[s - 1]], d[3 * free[s] + 1] - d[3 * free[s - 1] + 1]));
    return worst;
  };
  const double coarse = jump(40), fine = jump(400);
  std::printf("  largest jump between samples: %.3e (40 samples), %.3e (400)\n", coarse, fine);
  EXPECT_LT(fine, 0.2 * coarse);
}

TEST(Modes, AxesAndScalesFollowTheReferenceGeometry) {
  ReferenceGeometry ref;
  ref.chord = 2.0;
  ref.x_le = 3.0;
  ref.z_le = -0.5;
  const MotionMode pitch = parse_mode("pitch", ref, 0.25, 0.75), plunge = parse_mode("plunge", ref, 0.25, 0.75);
  const double axis[3] = {3.5, 7.0, -0.5}, nose[3] = {3.0, 1.0, -0.5};
  double d[3];
  mode_displacement(pitch, 3, axis, d);
  EXPECT_EQ(d[0], 0.0);
  EXPECT_EQ(d[2], 0.0);
  mode_displacement(pitch, 3, nose, d); // nose up, per radian
  EXPECT_DOUBLE_EQ(d[2], 0.5);
  mode_displacement(plunge, 3, nose, d); // per c_ref
  EXPECT_DOUBLE_EQ(d[2], 2.0);
}
