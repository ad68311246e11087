#include "mesh/kd_tree.hpp"

#include <algorithm>
#include <numeric>

namespace sdeu {

namespace {
constexpr int kLeaf = 8; // points per leaf
}

KdTree::KdTree(const std::vector<double> &points) : pts_(points), perm_(points.size() / 3) {
  std::iota(perm_.begin(), perm_.end(), 0);
  if (!perm_.empty()) build(0, int(perm_.size()));
}

int KdTree::build(int lo, int hi) {
  const int id = int(nodes_.size());
  nodes_.push_back(Node{lo, hi});
  Node n{lo, hi};
  for (int d = 0; d < 3; ++d) n.box_lo[d] = 1e300, n.box_hi[d] = -1e300;
  for (int i = lo; i < hi; ++i)
    for (int d = 0; d < 3; ++d)
      n.box_lo[d] = std::min(n.box_lo[d], pts_[3 * perm_[i] + d]), n.box_hi[d] = std::max(n.box_hi[d], pts_[3 * perm_[i] + d]);
  if (hi - lo > kLeaf) {
    int axis = 0;
    for (int d = 1; d < 3; ++d)
      if (n.box_hi[d] - n.box_lo[d] > n.box_hi[axis] - n.box_lo[axis]) axis = d;
    const int mid = (lo + hi) / 2;
    std::nth_element(perm_.begin() + lo, perm_.begin() + mid, perm_.begin() + hi,
                     [&](int a, int b) { return pts_[3 * a + axis] < pts_[3 * b + axis]; });
    n.leaf = false;
    n.left = build(lo, mid);
    n.right = build(mid, hi);
  }
  nodes_[id] = n;
  return id;
}

double KdTree::box_distance2(const Node &n, const double *p) const {
  double s = 0.0;
  for (int d = 0; d < 3; ++d) {
    const double e = std::max({0.0, n.box_lo[d] - p[d], p[d] - n.box_hi[d]});
    s += e * e;
  }
  return s;
}

// `heap`: a max-heap on the squared distance of the best k so far
void KdTree::search(int id, const double *p, int k, std::vector<std::pair<double, int>> &heap, bool seeded) const {
  const Node &n = nodes_[id];
  if (n.leaf) {
    for (int i = n.lo; i < n.hi; ++i) {
      const int j = perm_[i];
      const double dx = p[0] - pts_[3 * j], dy = p[1] - pts_[3 * j + 1], dz = p[2] - pts_[3 * j + 2];
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (int(heap.size()) < k) {
        heap.emplace_back(r2, j);
        std::push_heap(heap.begin(), heap.end());
      } else if (r2 < heap.front().first) {
        if (seeded && std::any_of(heap.begin(), heap.end(), [j](const std::pair<double, int> &h) { return h.second == j; }))
          continue; // a hint point, already in
        std::pop_heap(heap.begin(), heap.end());
        heap.back() = {r2, j};
        std::push_heap(heap.begin(), heap.end());
      }
    }
    return;
  }
  const double dl = box_distance2(nodes_[n.left], p), dr = box_distance2(nodes_[n.right], p);
  const int first = dl <= dr ? n.left : n.right, second = dl <= dr ? n.right : n.left;
  const double d_second = std::max(dl, dr);
  if (int(heap.size()) < k || std::min(dl, dr) < heap.front().first) search(first, p, k, heap, seeded);
  if (int(heap.size()) < k || d_second < heap.front().first) search(second, p, k, heap, seeded);
}

void KdTree::nearest(const double *p, int k, std::vector<std::pair<double, int>> *out) const {
  out->clear();
  if (nodes_.empty() || k <= 0) return;
  search(0, p, k, *out, false);
  std::sort_heap(out->begin(), out->end());
}

void KdTree::nearest(const double *p, int k, const std::vector<int> &hint,
                     std::vector<std::pair<double, int>> *out) const {
  out->clear();
  if (nodes_.empty() || k <= 0) return;
  // only a full heap of k hint points bounds the search (fewer: the plain search)
  if (int(hint.size()) != k) return nearest(p, k, out);
  for (int j : hint) {
    const double dx = p[0] - pts_[3 * j], dy = p[1] - pts_[3 * j + 1], dz = p[2] - pts_[3 * j + 2];
    out->emplace_back(dx * dx + dy * dy + dz * dz, j);
  }
  std::make_heap(out->begin(), out->end());
  search(0, p, k, *out, true);
  std::sort_heap(out->begin(), out->end());
}

} // namespace sdeu
