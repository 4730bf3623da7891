#include "lvstab/report/table.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "lvstab/core/error.h"

namespace lvstab::report {

NumberFormat NumberFormat::forColumn(std::span<const double> values) {
  NumberFormat f;
  double smallest = kFixedMax;
  for (double v : values) {
    const double magnitude = std::abs(v);
    if (!std::isfinite(v) || magnitude == 0.0) continue;
    if (magnitude < kFixedMin || magnitude >= kFixedMax) f.scientific_ = true;
    smallest = std::min(smallest, magnitude);
  }
  if (!f.scientific_ && smallest < 1.0) {
    const int extra = -static_cast<int>(std::floor(std::log10(smallest))) - 1;
    f.extra_decimals_ = std::clamp(extra, 0, kMaxExtraDecimals);
  }
  return f;
}

std::string NumberFormat::format(double value, int digits) const {
  if (!std::isfinite(value)) return "n/a";
  return scientific_ ? fmt::format("{:.{}e}", value, digits)
                     : fmt::format("{:.{}f}", value, digits + extra_decimals_);
}

std::vector<double> Cell::values() const {
  switch (kind_) {
    case Kind::kText:
      return {};
    case Kind::kNumber:
      return {value_};
    case Kind::kComplex:
      return {value_, imag_};
  }
  return {};
}

std::string Cell::render(const NumberFormat& format) const {
  switch (kind_) {
    case Kind::kText:
      return text_;
    case Kind::kNumber:
      return format.format(value_, digits_);
    case Kind::kComplex:
      return fmt::format("{} {} {}j", format.format(value_, digits_), imag_ < 0.0 ? "-" : "+",
                         format.format(std::abs(imag_), digits_));
  }
  return text_;
}

Table::Table(std::vector<std::string> headers, std::vector<Align> align)
    : headers_(std::move(headers)), align_(std::move(align)) {
  align_.resize(headers_.size(), Align::kRight);
}

void Table::addRow(std::vector<Cell> cells) {
  if (cells.size() != headers_.size()) {
    throw InternalError("report::Table: row has " + std::to_string(cells.size()) +
                        " cells, header has " + std::to_string(headers_.size()));
  }
  rows_.push_back(std::move(cells));
}

void Table::addSeparator() { rows_.emplace_back(); }

std::vector<std::vector<std::string>> Table::formattedRows() const {
  std::vector<NumberFormat> formats;
  for (std::size_t c = 0; c < headers_.size(); ++c) {
    std::vector<double> column;
    for (const auto& row : rows_) {
      if (row.empty()) continue;
      const std::vector<double> values = row[c].values();
      column.insert(column.end(), values.begin(), values.end());
    }
    formats.push_back(NumberFormat::forColumn(column));
  }
  std::vector<std::vector<std::string>> out;
  for (const auto& row : rows_) {
    std::vector<std::string> cells;
    for (std::size_t c = 0; c < row.size(); ++c) cells.push_back(row[c].render(formats[c]));
    out.push_back(std::move(cells));
  }
  return out;
}

std::string Table::render() const {
  const std::vector<std::vector<std::string>> rows = formattedRows();
  std::vector<std::size_t> width(headers_.size(), 0);
  for (std::size_t c = 0; c < headers_.size(); ++c) width[c] = headers_[c].size();
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::size_t total = 0;
  for (std::size_t w : width) total += w;
  total += headers_.empty() ? 0 : 2 * (headers_.size() - 1);

  auto render_row = [&](const std::vector<std::string>& cells) {
    std::string line;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (c > 0) line += "  ";
      const std::string pad(width[c] - cells[c].size(), ' ');
      line += align_[c] == Align::kLeft ? cells[c] + pad : pad + cells[c];
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    return line + "\n";
  };

  std::string out = render_row(headers_);
  out += std::string(total, '-') + "\n";
  for (const auto& row : rows) {
    out += row.empty() ? std::string(total, '-') + "\n" : render_row(row);
  }
  return out;
}

}  // namespace lvstab::report
