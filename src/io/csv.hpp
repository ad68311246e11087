// CSV tables (convergence histories, surface pressure, force coefficients):
// plain comma-separated values as read by spreadsheets, numpy.loadtxt /
// numpy.genfromtxt(comments='#', names=True), pandas.read_csv(comment='#')
// and gnuplot. RFC 4180 layout without quoting (column names must not need
// it):
//
//   # comment lines first, each starting with '#'
//   name_1,name_2,...
//   v11,v12,...               <- %.12g values, one row per line
//
// Non-finite values are written as nan, inf, -inf (read back by read_csv and
// by numpy/pandas).
#pragma once

#include <string>
#include <vector>

namespace sdeu {

// Writes the table atomically (write_file_atomically). `comment` may hold
// several lines; each becomes a line "# <text>". Throws std::runtime_error
// naming the path if there are no columns, a column name is empty or holds a
// comma, quote, '#' at its start or a line break, a row's length differs from
// the number of columns (naming the row), or writing fails.
void write_csv(const std::string &path, const std::vector<std::string> &columns,
               const std::vector<std::vector<double>> &rows, const std::string &comment = "");

// Reads a table written by write_csv (or any unquoted numeric CSV): lines
// starting with '#' and blank lines are skipped, the first other line holds
// the column names (stored in *columns if not null; surrounding blanks
// trimmed), every following line one row. Throws std::runtime_error naming
// the file and line for a missing file, a missing header, a row with the
// wrong number of values or a value that is not a number.
std::vector<std::vector<double>> read_csv(const std::string &path, std::vector<std::string> *columns);

} // namespace sdeu
