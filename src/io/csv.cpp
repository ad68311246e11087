// CSV writer/reader; layout in csv.hpp. Numbers go through std::to_chars /
// std::from_chars ("%.12g" equivalent), independent of the C locale.
#include "io/csv.hpp"

#include "io/json.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace sdeu {

namespace {

void append_number(std::string &out, double v) {
  if (std::isnan(v)) { out += "nan"; return; }
  if (std::isinf(v)) { out += v > 0 ? "inf" : "-inf"; return; }
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 12);
  out.append(buf, r.ptr);
}

std::string trim(const std::string &s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::vector<std::string> split(const std::string &line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

} // namespace

void write_csv(const std::string &path, const std::vector<std::string> &columns,
               const std::vector<std::vector<double>> &rows, const std::string &comment) {
  const auto bad = [&](const std::string &what) {
    throw std::runtime_error("csv file '" + path + "': cannot write: " + what);
  };
  if (columns.empty()) bad("no columns");
  for (const auto &c : columns)
    if (c.empty() || c.find_first_of(",\"\r\n") != std::string::npos || c[0] == '#' || trim(c) != c)
      bad("unusable column name '" + c + "'");
  std::string out;
  if (!comment.empty()) {
    std::size_t start = 0;
    while (start <= comment.size()) {
      auto nl = comment.find('\n', start);
      if (nl == std::string::npos) nl = comment.size();
      std::string text = comment.substr(start, nl - start);
      if (!text.empty() && text.back() == '\r') text.pop_back();
      out += text.empty() ? "#\n" : "# " + text + "\n";
      start = nl + 1;
    }
  }
  for (std::size_t c = 0; c < columns.size(); ++c) out += (c ? "," : "") + columns[c];
  out += '\n';
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != columns.size())
      bad("row " + std::to_string(r) + " has " + std::to_string(rows[r].size()) + " values for " +
          std::to_string(columns.size()) + " columns");
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      if (c) out += ',';
      append_number(out, rows[r][c]);
    }
    out += '\n';
  }
  write_file_atomically(path, out);
}

std::vector<std::vector<double>> read_csv(const std::string &path, std::vector<std::string> *columns) {
  const auto fail = [&](std::size_t line, const std::string &what) {
    throw std::runtime_error("csv file '" + path + "'" + (line ? ", line " + std::to_string(line) : "") + ": " +
                             what);
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(0, "cannot open (missing or unreadable)");
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  std::string line;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> cells = split(t);
    if (names.empty()) {
      for (const auto &c : cells)
        if (c.empty()) fail(lineno, "empty column name in the header");
      names = std::move(cells);
      continue;
    }
    if (cells.size() != names.size())
      fail(lineno, std::to_string(cells.size()) + " values for " + std::to_string(names.size()) + " columns");
    std::vector<double> row(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string &s = cells[c];
      const char *first = s.data(), *last = s.data() + s.size();
      if (first < last && *first == '+') ++first; // from_chars refuses a leading '+'
      const auto r = std::from_chars(first, last, row[c]);
      if (s.empty() || r.ec != std::errc() || r.ptr != last)
        fail(lineno, "column '" + names[c] + "': '" + s + "' is not a number");
    }
    rows.push_back(std::move(row));
  }
  if (names.empty()) fail(0, "no header line");
  if (columns) *columns = names;
  return rows;
}

} // namespace sdeu
