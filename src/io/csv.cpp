#include "lvstab/io/csv.h"

#include <cctype>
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

std::string csvHeaderCell(const CsvColumn& column) {
  if (column.unit.find_first_of("[],\"\r\n") != std::string::npos) {
    throw InternalError(fmt::format("CSV column '{}': unit '{}' with a bracket, comma or quote",
                                    column.name, column.unit));
  }
  std::string name = column.name.empty() ? std::string("_") : column.name;
  for (char& c : name) {
    if (std::isspace(static_cast<unsigned char>(c)) != 0 || c == ',' || c == '"') c = '_';
  }
  return column.unit.empty() ? name : fmt::format("{} [{}]", name, column.unit);
}

std::string csvNumber(double value) {
  if (!std::isfinite(value)) return {};
  return fmt::format("{}", value);
}

CsvWriter::CsvWriter(std::vector<CsvColumn> columns) : columns_(std::move(columns)) {
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    out_ += (c > 0 ? "," : "") + csvHeaderCell(columns_[c]);
  }
  out_ += "\n";
}

void CsvWriter::cell(std::string_view text) {
  if (cells_in_row_ == columns_.size()) {
    throw InternalError(fmt::format("CsvWriter: more than {} cells in a row", columns_.size()));
  }
  if (cells_in_row_ > 0) out_ += ',';
  out_ += text;
  ++cells_in_row_;
}

CsvWriter& CsvWriter::number(double value) {
  cell(csvNumber(value));
  return *this;
}

CsvWriter& CsvWriter::number(const std::optional<double>& value) {
  cell(value ? csvNumber(*value) : std::string());
  return *this;
}

CsvWriter& CsvWriter::integer(long long value) {
  cell(fmt::format("{}", value));
  return *this;
}

CsvWriter& CsvWriter::text(std::string_view value) {
  if (value.find_first_of(",\"\r\n") == std::string_view::npos) {
    cell(value);
    return *this;
  }
  std::string quoted = "\"";
  for (char c : value) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  cell(quoted + "\"");
  return *this;
}

CsvWriter& CsvWriter::empty() {
  cell({});
  return *this;
}

void CsvWriter::endRow() {
  if (cells_in_row_ != columns_.size()) {
    throw InternalError(fmt::format("CsvWriter: a row of {} cells, the header has {}",
                                    cells_in_row_, columns_.size()));
  }
  out_ += '\n';
  cells_in_row_ = 0;
}

std::string CsvWriter::str() const {
  if (cells_in_row_ != 0) throw InternalError("CsvWriter: the last row was not ended");
  return out_;
}

}  // namespace lvstab::io
