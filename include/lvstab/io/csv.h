// lvstab — reading numeric CSV tables (frequency responses, measured elements).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace lvstab::io {

/// A numeric table: a header row of column names, then rows of finite numbers.
struct CsvTable {
  std::string file;
  std::vector<std::string> columns;
  Eigen::MatrixXd values;  ///< rows x columns

  /// Index of a column by name; throws InputError naming the file and the column.
  [[nodiscard]] Eigen::Index columnIndex(const std::string& name) const;
};

/// Reads a CSV file with a header line. Blank lines and lines starting with '#' are
/// skipped. Throws InputError with `file:line: ...` for a ragged row, a value that is not
/// a number, NaN or infinity, or an empty table.
CsvTable readCsv(const std::filesystem::path& path);

}  // namespace lvstab::io
