// VTK XML StructuredGrid / vtkMultiBlockDataSet writer; see vtk.hpp for the
// format reference.
#include "io/vtk.hpp"

#include "io/json.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <stdexcept>
#include <string>

namespace sdeu {

namespace {

// XML attribute value escaping (field and block names are user text).
std::string xml_escape(const std::string &s) {
  std::string out;
  for (char c : s) {
    switch (c) {
    case '&': out += "&amp;"; break;
    case '<': out += "&lt;"; break;
    case '>': out += "&gt;"; break;
    case '"': out += "&quot;"; break;
    case '\'': out += "&apos;"; break;
    default: out += c;
    }
  }
  return out;
}

std::string extent_string(const Block &b) {
  return "0 " + std::to_string(b.ni) + " 0 " + std::to_string(b.nj) + " 0 " + std::to_string(b.nk);
}

void check_inputs(const Grid &grid, const std::vector<CellField> &fields, const std::string &stem) {
  if (stem.empty()) throw std::runtime_error("write_vtk: empty file stem");
  if (grid.blocks.empty()) throw std::runtime_error("write_vtk: grid has no blocks");
  for (std::size_t n = 0; n < grid.blocks.size(); ++n) {
    const Block &b = grid.blocks[n];
    const std::size_t nn = b.node_count();
    if (b.ni < 1 || b.nj < 1 || b.nk < 0 || (grid.dim == 3 && b.nk < 1) || (grid.dim == 2 && b.nk != 0))
      throw std::runtime_error("write_vtk: block " + std::to_string(n) + " has invalid cell counts");
    if (b.x.size() != nn || b.y.size() != nn || (grid.dim == 3 && b.z.size() != nn))
      throw std::runtime_error("write_vtk: block " + std::to_string(n) +
                               " coordinate arrays do not match its node count");
  }
  const std::size_t cells = grid.cell_count();
  std::set<std::string> names;
  for (const CellField &f : fields) {
    const std::string what = "write_vtk: field '" + f.name + "'";
    if (f.name.empty()) throw std::runtime_error("write_vtk: a field has an empty name");
    if (!names.insert(f.name).second) throw std::runtime_error(what + " appears twice");
    if (f.components != 1 && f.components != 3)
      throw std::runtime_error(what + " has " + std::to_string(f.components) + " components (1 or 3 allowed)");
    if (f.values.size() != std::size_t(f.components) * cells)
      throw std::runtime_error(what + " has " + std::to_string(f.values.size()) + " values, expected " +
                               std::to_string(f.components) + " x " + std::to_string(cells) + " cells");
    for (std::size_t m = 0; m < f.values.size(); ++m)
      if (!std::isfinite(f.values[m]))
        throw std::runtime_error(what + " has a " + (std::isnan(f.values[m]) ? "NaN" : "infinite") +
                                 " value at cell " + std::to_string(m / f.components));
  }
}

// The appended block of a VTK XML file (encoding "raw"): each array as its
// byte count (UInt64, the header_type) and its little-endian Float64 values;
// `offset` of an array is where its count starts, after the '_' marker.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "write_vtk writes the machine's bytes as LittleEndian");
struct AppendedData {
  std::string bytes;
  template <class Get> std::size_t add(std::size_t count, Get get) {
    const std::size_t offset = bytes.size();
    const std::uint64_t n = count * sizeof(double);
    bytes.append(reinterpret_cast<const char *>(&n), sizeof n);
    const std::size_t at = bytes.size();
    bytes.resize(at + n);
    char *out = bytes.data() + at;
    for (std::size_t m = 0; m < count; ++m) {
      const double v = get(m);
      std::memcpy(out + m * sizeof v, &v, sizeof v);
    }
    return offset;
  }
};

std::string block_file_text(const Grid &grid, std::size_t n, std::size_t first_cell,
                            const std::vector<CellField> &fields) {
  const Block &b = grid.blocks[n];
  const std::size_t cells = b.cell_count(), nodes = b.node_count();
  const std::string ext = extent_string(b);
  AppendedData data;
  std::string out;
  out += "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"StructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  out += "  <StructuredGrid WholeExtent=\"" + ext + "\">\n";
  out += "    <Piece Extent=\"" + ext + "\">\n";
  out += "      <CellData>\n";
  for (const CellField &f : fields) {
    const double *v = f.values.data() + first_cell * f.components;
    const std::size_t offset = data.add(cells * f.components, [&](std::size_t m) { return v[m]; });
    out += "        <DataArray type=\"Float64\" Name=\"" + xml_escape(f.name) + "\" NumberOfComponents=\"" +
           std::to_string(f.components) + "\" format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
  }
  out += "      </CellData>\n";
  const std::size_t offset = data.add(3 * nodes, [&](std::size_t m) {
    const std::size_t p = m / 3;
    switch (m % 3) {
    case 0: return b.x[p];
    case 1: return b.y[p];
    default: return grid.dim == 3 ? b.z[p] : 0.0;
    }
  });
  out += "      <Points>\n"
         "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" offset=\"" +
         std::to_string(offset) + "\"/>\n"
         "      </Points>\n"
         "    </Piece>\n"
         "  </StructuredGrid>\n"
         "  <AppendedData encoding=\"raw\">\n   _";
  out += data.bytes;
  out += "\n  </AppendedData>\n"
         "</VTKFile>\n";
  return out;
}

} // namespace

void write_vtk(const Grid &grid, const std::vector<CellField> &fields, const std::string &dir,
               const std::string &stem) {
  check_inputs(grid, fields, stem);
  make_output_directory(dir);
  const std::string prefix = dir.back() == '/' ? dir : dir + "/";
  std::string index = "<?xml version=\"1.0\"?>\n"
                      "<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\" byte_order=\"LittleEndian\" "
                      "header_type=\"UInt64\">\n"
                      "  <vtkMultiBlockDataSet>\n";
  std::size_t first_cell = 0;
  for (std::size_t n = 0; n < grid.blocks.size(); ++n) {
    const std::string file = stem + "_b" + std::to_string(n) + ".vts";
    write_file_atomically(prefix + file, block_file_text(grid, n, first_cell, fields));
    first_cell += grid.blocks[n].cell_count();
    const std::string &bn = grid.blocks[n].name;
    index += "    <DataSet index=\"" + std::to_string(n) + "\" name=\"" +
             xml_escape(bn.empty() ? "block" + std::to_string(n) : bn) + "\" file=\"" + xml_escape(file) +
             "\"/>\n";
  }
  index += "  </vtkMultiBlockDataSet>\n</VTKFile>\n";
  // The index last: it never names a block file that was not written.
  write_file_atomically(prefix + stem + ".vtm", index);
}

} // namespace sdeu
