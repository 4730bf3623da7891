// lvstab — numeric CSV tables: reading (frequency responses, measured elements) and the one
// writer every CSV file of the program goes through (header convention, number format).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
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

/// One column of a CSV file the program writes: a snake_case name (or a field path such as
/// `structure.nodes[2].mass`, or a name from the model file) and its SI unit as written in
/// the header ("Hz", "N s/m", "kg^-1/2"; "1" for a dimensionless number; empty
/// for a text column such as a DOF label or a status).
struct CsvColumn {
  std::string name;
  std::string unit;
};

/// The header cell of a column: `name [unit]`, or `name` for a text column. This is the
/// convention of every CSV file lvstab writes (docs/architecture.md, "Output files and printed
/// numbers"). Whitespace, commas and quotes in the name become '_' (names from model files), so
/// that the name never holds a space and `^(\S+)( \[([^]]*)\])?$` parses every cell. Throws
/// InternalError for a unit with a bracket, a comma or a quote.
std::string csvHeaderCell(const CsvColumn& column);

/// The shortest text that reads back as the same double (fmt's "{}": 0.1, never
/// 0.10000000000000001); an empty cell for NaN or infinity (no value).
std::string csvNumber(double value);

/// Builds a CSV file cell by cell: the header from the columns, then rows whose cell count
/// must match (InternalError otherwise). Numbers in shortest round-trip form, a missing
/// value as an empty cell, text quoted when it holds a comma, a quote or a line break.
///
///   io::CsvWriter csv({{"frequency", "Hz"}, {"gain", "dB"}});
///   csv.number(f).number(g).endRow();
///   std::string text = csv.str();
class CsvWriter {
 public:
  explicit CsvWriter(std::vector<CsvColumn> columns);
  CsvWriter& number(double value);
  /// An empty cell when there is no value.
  CsvWriter& number(const std::optional<double>& value);
  CsvWriter& integer(long long value);
  CsvWriter& text(std::string_view value);
  CsvWriter& empty();
  /// Ends the row; InternalError when it does not have one cell per column.
  void endRow();
  [[nodiscard]] const std::vector<CsvColumn>& columns() const { return columns_; }
  /// The whole file: header line and rows, each ending in '\n'.
  [[nodiscard]] std::string str() const;

 private:
  void cell(std::string_view text);
  std::vector<CsvColumn> columns_;
  std::string out_;
  std::size_t cells_in_row_ = 0;
};

}  // namespace lvstab::io
