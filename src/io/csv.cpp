#include "lvstab/io/csv.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "lvstab/core/error.h"

namespace lvstab::io {

namespace {
std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(trim(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}
}  // namespace

Eigen::Index CsvTable::columnIndex(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<Eigen::Index>(i);
  }
  throw InputError(fmt::format("{}: no column named '{}'", file, name));
}

CsvTable readCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the file for reading", path.string()));
  CsvTable table;
  table.file = path.string();
  std::vector<std::vector<double>> rows;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string text = trim(line);
    if (text.empty() || text[0] == '#') continue;
    std::vector<std::string> fields = splitFields(text);
    if (table.columns.empty()) {
      table.columns = fields;
      continue;
    }
    if (fields.size() != table.columns.size()) {
      throw InputError(fmt::format("{}:{}: expected {} values (as in the header), found {}",
                                   table.file, line_number, table.columns.size(), fields.size()));
    }
    std::vector<double> row;
    row.reserve(fields.size());
    for (std::size_t c = 0; c < fields.size(); ++c) {
      double value = 0.0;
      const std::string& f = fields[c];
      const auto result = std::from_chars(f.data(), f.data() + f.size(), value);
      if (f.empty() || result.ec != std::errc() || result.ptr != f.data() + f.size()) {
        throw InputError(fmt::format("{}:{}: column '{}': expected a number, found '{}'",
                                     table.file, line_number, table.columns[c], f));
      }
      if (!std::isfinite(value)) {
        throw InputError(fmt::format("{}:{}: column '{}': expected a finite number, found '{}'",
                                     table.file, line_number, table.columns[c], f));
      }
      row.push_back(value);
    }
    rows.push_back(std::move(row));
  }
  if (table.columns.empty()) throw InputError(fmt::format("{}: the file is empty", table.file));
  if (rows.empty()) throw InputError(fmt::format("{}: a header but no data rows", table.file));
  table.values.resize(static_cast<Eigen::Index>(rows.size()),
                      static_cast<Eigen::Index>(table.columns.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      table.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
    }
  }
  return table;
}

}  // namespace lvstab::io
