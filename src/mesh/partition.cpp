#include "mesh/partition.hpp"

#include <algorithm>

namespace sdeu {

CellRange contiguous_range(std::size_t cells, int rank, int size) {
  const std::size_t n = std::size_t(size), r = std::size_t(rank), base = cells / n, extra = cells % n;
  CellRange c;
  c.first = r * base + std::min(r, extra);
  c.end = c.first + base + (r < extra ? 1 : 0);
  return c;
}

Connectivity local_connectivity(const Connectivity &g, CellRange r, LocalNumbering *num) {
  const auto owned = [&](int c) { return c != kNoCell && std::size_t(c) >= r.first && std::size_t(c) < r.end; };
  num->owned = r.size();
  num->first = r.first;
  num->face_global.clear();
  std::vector<int> ghosts;
  for (std::size_t fi = 0; fi < g.faces.size(); ++fi) {
    const Face &f = g.faces[fi];
    if (!owned(f.cell[1]) && !owned(f.cell[2])) continue;
    num->face_global.push_back(fi);
    for (int c : f.cell)
      if (c != kNoCell && !owned(c)) ghosts.push_back(c);
  }
  std::sort(ghosts.begin(), ghosts.end());
  ghosts.erase(std::unique(ghosts.begin(), ghosts.end()), ghosts.end());
  num->cell_global.resize(r.size());
  for (std::size_t c = 0; c < r.size(); ++c) num->cell_global[c] = int(r.first + c);
  num->cell_global.insert(num->cell_global.end(), ghosts.begin(), ghosts.end());
  const auto local_id = [&](int c) -> int {
    if (c == kNoCell) return kNoCell;
    if (owned(c)) return int(std::size_t(c) - r.first);
    return int(r.size() + std::size_t(std::lower_bound(ghosts.begin(), ghosts.end(), c) - ghosts.begin()));
  };

  Connectivity l;
  l.dim = g.dim;
  l.cells = num->cell_global.size();
  l.nodes = g.nodes; // global node ids
  l.block_cell_offset = g.block_cell_offset;
  l.block_node_offset = g.block_node_offset;
  for (int c : num->cell_global) {
    l.cell_nodes.push_back(g.cell_nodes[std::size_t(c)]);
    l.cell_index.push_back(g.cell_index[std::size_t(c)]);
  }
  for (std::size_t fi : num->face_global) {
    Face f = g.faces[fi];
    for (int &c : f.cell) c = local_id(c);
    if (fi < g.interior_faces) ++l.interior_faces;
    l.faces.push_back(f);
  }
  return l;
}

} // namespace sdeu
