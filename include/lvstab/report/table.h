// lvstab — plain-text tables for the terminal.
#pragma once

#include <complex>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace lvstab::report {

enum class Align { kLeft, kRight };

/// A number printed in a table: `digits` decimals in fixed notation, or `digits` decimals
/// of the mantissa in scientific notation; which of the two is chosen for the whole column
/// (see NumberFormat).
struct Number {
  double value = 0.0;
  int digits = 4;
};

/// A complex number printed as `re + imj` (or `re - |im|j`), both parts in the column's
/// notation.
struct ComplexNumber {
  std::complex<double> value;
  int digits = 4;
};

/// The one rule for numbers in terminal tables: a column is printed in fixed notation when
/// every finite nonzero magnitude in it lies in [kFixedMin, kFixedMax), otherwise the whole
/// column is scientific; fixed and scientific are never mixed in a column. In fixed notation
/// the whole column gets the extra decimals (at most kMaxExtraDecimals) that keep `digits`
/// significant digits in its smallest magnitude: damping ratios 0.31 and 0.0097 at 4 digits
/// print 0.310100 and 0.009746. NaN and infinity print as "n/a".
class NumberFormat {
 public:
  static constexpr double kFixedMin = 1e-4;
  static constexpr double kFixedMax = 1e7;
  static constexpr int kMaxExtraDecimals = 3;
  /// The notation that fits every value of a column.
  static NumberFormat forColumn(std::span<const double> values);
  [[nodiscard]] bool scientific() const { return scientific_; }
  [[nodiscard]] std::string format(double value, int digits) const;

 private:
  bool scientific_ = false;
  int extra_decimals_ = 0;
};

/// A table cell: text as given, or a number formatted with its column's notation.
class Cell {
 public:
  Cell(std::string text) : text_(std::move(text)) {}  // NOLINT(google-explicit-constructor)
  Cell(const char* text) : text_(text) {}             // NOLINT(google-explicit-constructor)
  Cell(Number number)
      : value_(number.value), digits_(number.digits), kind_(Kind::kNumber) {}  // NOLINT
  Cell(ComplexNumber number)  // NOLINT(google-explicit-constructor)
      : value_(number.value.real()),
        imag_(number.value.imag()),
        digits_(number.digits),
        kind_(Kind::kComplex) {}
  [[nodiscard]] bool isNumber() const { return kind_ != Kind::kText; }
  /// The values that choose the column's notation (none for text; re and im for complex).
  [[nodiscard]] std::vector<double> values() const;
  /// The cell as printed with the column's notation.
  [[nodiscard]] std::string render(const NumberFormat& format) const;

 private:
  enum class Kind { kText, kNumber, kComplex };
  std::string text_;
  double value_ = 0.0;
  double imag_ = 0.0;
  int digits_ = 4;
  Kind kind_ = Kind::kText;
};

/// The number, or the text `missing` when there is none.
inline Cell numberOr(const std::optional<double>& value, int digits, const char* missing = "-") {
  return value ? Cell(Number{*value, digits}) : Cell(missing);
}

/// A text table with a header row; columns are padded to their widest cell. Numeric cells
/// (report::Number) are formatted at render time, one notation per column (NumberFormat).
///
///   report::Table t({"index", "frequency (Hz)"}, {Align::kRight, Align::kRight});
///   t.addRow({"1", report::Number{12.345, 3}});
///   std::cout << t.render();
class Table {
 public:
  explicit Table(std::vector<std::string> headers, std::vector<Align> align = {});
  /// Adds a row; throws InternalError when the cell count differs from the header's.
  void addRow(std::vector<Cell> cells);
  /// Adds a full-width separator line before the next row.
  void addSeparator();
  [[nodiscard]] std::size_t rowCount() const { return rows_.size(); }
  /// The table, header underlined, one line per row, each line ending in '\n'.
  [[nodiscard]] std::string render() const;

 private:
  [[nodiscard]] std::vector<std::vector<std::string>> formattedRows() const;
  std::vector<std::string> headers_;
  std::vector<Align> align_;
  std::vector<std::vector<Cell>> rows_;  // an empty row is a separator
};

}  // namespace lvstab::report
