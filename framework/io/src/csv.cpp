// The project's CSV reader: a numeric table with a header row, by column, with file:line errors.
#include <millsim/io/csv.hpp>

#include <millsim/error.hpp>

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

bool CsvColumns::has(const std::string& name) const {
  return std::find(names.begin(), names.end(), name) != names.end();
}

const std::vector<double>& CsvColumns::operator[](const std::string& name) const {
  auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw InputError(file.string() + ": no column '" + name + "'");
  return columns[static_cast<std::size_t>(it - names.begin())];
}

namespace {

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

double parse_csv_number(const std::string& cell, const fs::path& file, int line, const std::string& column) {
  std::size_t used = 0;
  double value = std::numeric_limits<double>::quiet_NaN();
  try {
    value = std::stod(cell, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != cell.size())
    throw InputError(file.string() + ":" + std::to_string(line) + ": column '" + column + "': expected a number, got '" +
                     cell + "'");
  return value;
}

CsvColumns read_csv_columns(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot read (missing? the run needs the recorder that writes it)");
  CsvColumns table;
  table.file = file;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    std::vector<std::string> cells = split_commas(line);
    if (table.names.empty()) {
      table.names = cells;
      table.columns.resize(cells.size());
      table.header_line = number;
      continue;
    }
    if (cells.size() != table.names.size())
      throw InputError(file.string() + ":" + std::to_string(number) + ": expected " + std::to_string(table.names.size()) +
                       " values, got " + std::to_string(cells.size()));
    for (std::size_t c = 0; c < cells.size(); ++c) table.columns[c].push_back(parse_csv_number(cells[c], file, number, table.names[c]));
    table.lines.push_back(number);
  }
  if (table.names.empty()) throw InputError(file.string() + ": empty file (expected a header row)");
  return table;
}

}  // namespace millsim
