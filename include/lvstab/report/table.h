// lvstab — plain-text tables for the terminal.
#pragma once

#include <string>
#include <vector>

namespace lvstab::report {

enum class Align { kLeft, kRight };

/// A text table with a header row; columns are padded to their widest cell.
///
///   report::Table t({"index", "frequency (Hz)"}, {Align::kRight, Align::kRight});
///   t.addRow({"1", "12.345"});
///   std::cout << t.render();
class Table {
 public:
  explicit Table(std::vector<std::string> headers, std::vector<Align> align = {});
  /// Adds a row; throws InternalError when the cell count differs from the header's.
  void addRow(std::vector<std::string> cells);
  /// Adds a full-width separator line before the next row.
  void addSeparator();
  [[nodiscard]] std::size_t rowCount() const { return rows_.size(); }
  /// The table, header underlined, one line per row, each line ending in '\n'.
  [[nodiscard]] std::string render() const;

 private:
  std::vector<std::string> headers_;
  std::vector<Align> align_;
  std::vector<std::vector<std::string>> rows_;  // an empty row is a separator
};

}  // namespace lvstab::report
