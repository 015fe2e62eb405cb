#pragma once
/// The project's CSV reader (docs/report.md): the recorders' numeric tables with a header row, read
/// by column, with the file and line of a bad value in every error.
#include <millsim/export.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace millsim {

/// A numeric CSV table with a header row (the recorders' files), by column.
struct MILLSIM_API CsvColumns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  bool has(const std::string& name) const;
  /// The column of that name; throws InputError naming the file if it is missing.
  const std::vector<double>& operator[](const std::string& name) const;
  std::filesystem::path file;
  int header_line = 0;     ///< the file's line of the header row (1-based)
  std::vector<int> lines;  ///< the file's line of each row, for messages about a row
};

/// Reads a recorder's CSV; throws InputError with the file and line of a bad value.
MILLSIM_API CsvColumns read_csv_columns(const std::filesystem::path& file);

/// One CSV cell as a number, the whole cell; otherwise InputError "<file>:<line>: column
/// '<column>': expected a number, got '<cell>'".
MILLSIM_API double parse_csv_number(const std::string& cell, const std::filesystem::path& file, int line,
                                    const std::string& column);

}  // namespace millsim
