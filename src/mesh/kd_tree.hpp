// A static 3D kd-tree over a point set, for the k nearest neighbours of a
// query point in O(log N + k log k): what makes the grid deformation of
// motion_modes.cpp cost O(nodes · k log(wall nodes)) instead of
// O(nodes × wall nodes). Built once by median splits on the widest axis;
// subtrees are pruned by the distance to their bounding boxes.
#pragma once

#include <utility>
#include <vector>

namespace sdeu {

class KdTree {
public:
  explicit KdTree(const std::vector<double> &points); // 3 per point
  // the k nearest points (all of them if fewer) as (squared distance,
  // index), nearest first
  void nearest(const double *p, int k, std::vector<std::pair<double, int>> *out) const;
  // the same, started from candidate points (indices, distinct): with the
  // neighbours of a nearby query they bound the k-th distance from the start
  // and most subtrees are pruned at once (the grid deformation queries node
  // after node along grid lines). The same k points as without the hint,
  // up to the choice among points at exactly the k-th distance.
  void nearest(const double *p, int k, const std::vector<int> &hint, std::vector<std::pair<double, int>> *out) const;
  std::size_t size() const { return pts_.size() / 3; }
  // squared distance from p to the bounding box of all points (a lower
  // bound of the distance to the nearest)
  double distance2_to_bounds(const double *p) const { return nodes_.empty() ? 1e300 : box_distance2(nodes_[0], p); }

private:
  struct Node {
    int lo, hi;                // points perm_[lo, hi)
    bool leaf = true;
    int left = -1, right = -1;
    double box_lo[3], box_hi[3]; // bounding box of its points: prunes far queries too
  };
  double box_distance2(const Node &n, const double *p) const;
  int build(int lo, int hi);
  // `seeded`: the heap may hold points the leaves meet again (skipped)
  void search(int node, const double *p, int k, std::vector<std::pair<double, int>> &heap, bool seeded) const;
  std::vector<double> pts_;
  std::vector<int> perm_;
  std::vector<Node> nodes_;
};

} // namespace sdeu
