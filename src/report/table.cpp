#include "lvstab/report/table.h"

#include <algorithm>

#include "lvstab/core/error.h"

namespace lvstab::report {

Table::Table(std::vector<std::string> headers, std::vector<Align> align)
    : headers_(std::move(headers)), align_(std::move(align)) {
  align_.resize(headers_.size(), Align::kRight);
}

void Table::addRow(std::vector<std::string> cells) {
  if (cells.size() != headers_.size()) {
    throw InternalError("report::Table: row has " + std::to_string(cells.size()) +
                        " cells, header has " + std::to_string(headers_.size()));
  }
  rows_.push_back(std::move(cells));
}

void Table::addSeparator() { rows_.emplace_back(); }

std::string Table::render() const {
  std::vector<std::size_t> width(headers_.size(), 0);
  for (std::size_t c = 0; c < headers_.size(); ++c) width[c] = headers_[c].size();
  for (const auto& row : rows_) {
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
  for (const auto& row : rows_) {
    out += row.empty() ? std::string(total, '-') + "\n" : render_row(row);
  }
  return out;
}

}  // namespace lvstab::report
