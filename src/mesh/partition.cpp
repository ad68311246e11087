#include "mesh/partition.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace sdeu {

PartitionCut parse_partition_cut(const std::string &name) {
  const auto index = [](char c) { return c == 'i' || c == 'j' || c == 'k'; };
  PartitionCut cut;
  if (name == "natural") return cut;
  if ((name.size() == 1 && index(name[0])) || (name.size() == 2 && index(name[0]) && index(name[1]) && name[0] != name[1])) {
    cut.first = name[0];
    cut.then = name.size() == 2 ? name[1] : 0;
    return cut;
  }
  throw std::invalid_argument("unknown partition cut '" + name +
                              "' (natural; i, j or k; or two different of them, e.g. ji)");
}

std::string partition_cut_name(PartitionCut cut) {
  if (cut.natural()) return "natural";
  return cut.then ? std::string{cut.first, cut.then} : std::string(1, cut.first);
}

namespace {
// cells [first, end) of `cells` (natural ids) over ranks [r0, r0 + n): ordered
// by the index `dir` (ties in natural order), cut into n ranges balanced by
// count, or, with `then`, into two halves of the ranks (n/2 and the rest, cells
// in proportion) each cut again along `then`.
void cut_cells(const Connectivity &g, std::vector<int> &cells, std::size_t first, std::size_t end, int r0, int n,
               char dir, char then, std::vector<int> *owner) {
  const auto index = [&](int c, char d) {
    const CellIndex &ci = g.cell_index[std::size_t(c)];
    return d == 'i' ? ci.i : d == 'j' ? ci.j : ci.k;
  };
  std::stable_sort(cells.begin() + long(first), cells.begin() + long(end),
                   [&](int a, int b) { return index(a, dir) < index(b, dir); });
  const std::size_t m = end - first;
  if (then && n > 1) {
    const int n1 = n / 2;
    const std::size_t mid = first + m * std::size_t(n1) / std::size_t(n);
    cut_cells(g, cells, first, mid, r0, n1, then, 0, owner);
    cut_cells(g, cells, mid, end, r0 + n1, n - n1, then, 0, owner);
    return;
  }
  for (int r = 0; r < n; ++r) {
    const std::size_t a = first + m * std::size_t(r) / std::size_t(n), b = first + m * std::size_t(r + 1) / std::size_t(n);
    for (std::size_t c = a; c < b; ++c) (*owner)[std::size_t(cells[c])] = r0 + r;
  }
}
} // namespace

CellPartition partition_cells(const Connectivity &g, int size, PartitionCut cut) {
  const std::size_t n = g.cells, s = std::size_t(size);
  CellPartition p;
  p.offset.resize(s + 1);
  if (cut.natural() || size == 1) { // contiguous ranges, the remainder on the first ranks
    for (std::size_t r = 0; r <= s; ++r) p.offset[r] = r * (n / s) + std::min(r, n % s);
    return p;
  }
  std::vector<int> owner(n), cells(n);
  std::iota(cells.begin(), cells.end(), 0);
  cut_cells(g, cells, 0, n, 0, size, cut.first, cut.then, &owner);
  // PETSc order: rank by rank, natural order within a rank
  std::vector<std::size_t> count(s, 0);
  for (int r : owner) ++count[std::size_t(r)];
  for (std::size_t r = 0; r < s; ++r) p.offset[r + 1] = p.offset[r] + count[r];
  p.natural_of_petsc.resize(n);
  p.petsc_of_natural.resize(n);
  std::vector<std::size_t> next(p.offset.begin(), p.offset.end() - 1);
  for (std::size_t c = 0; c < n; ++c) {
    const std::size_t id = next[std::size_t(owner[c])]++;
    p.natural_of_petsc[id] = int(c);
    p.petsc_of_natural[c] = int(id);
  }
  return p;
}

Connectivity local_connectivity(const Connectivity &g, const CellPartition &part, int rank, LocalNumbering *num) {
  const std::size_t first = part.offset[std::size_t(rank)], end = part.offset[std::size_t(rank) + 1];
  const auto owned = [&](int c) {
    if (c == kNoCell) return false;
    const std::size_t id = std::size_t(part.petsc(c));
    return id >= first && id < end;
  };
  num->owned = end - first;
  num->first = first;
  num->face_global.clear();
  num->natural_of_petsc = part.natural_of_petsc;
  std::vector<int> ghosts; // PETSc ids
  for (std::size_t fi = 0; fi < g.faces.size(); ++fi) {
    const Face &f = g.faces[fi];
    if (!owned(f.cell[1]) && !owned(f.cell[2])) continue;
    num->face_global.push_back(fi);
    for (int c : f.cell)
      if (c != kNoCell && !owned(c)) ghosts.push_back(part.petsc(c));
  }
  std::sort(ghosts.begin(), ghosts.end());
  ghosts.erase(std::unique(ghosts.begin(), ghosts.end()), ghosts.end());
  num->cell_petsc.resize(num->owned);
  std::iota(num->cell_petsc.begin(), num->cell_petsc.end(), int(first));
  num->cell_petsc.insert(num->cell_petsc.end(), ghosts.begin(), ghosts.end());
  num->cell_global.resize(num->cell_petsc.size());
  for (std::size_t c = 0; c < num->cell_petsc.size(); ++c) num->cell_global[c] = part.natural(num->cell_petsc[c]);
  const auto local_id = [&](int c) -> int {
    if (c == kNoCell) return kNoCell;
    const int id = part.petsc(c);
    if (owned(c)) return int(std::size_t(id) - first);
    return int(num->owned + std::size_t(std::lower_bound(ghosts.begin(), ghosts.end(), id) - ghosts.begin()));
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
