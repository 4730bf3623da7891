#include "lvstab/structure/matrix_market.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/io/atomic_file.h"

namespace lvstab::structure {

namespace {

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::string trimmed(const std::string& line) {
  const std::size_t begin = line.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return {};
  const std::size_t end = line.find_last_not_of(" \t\r");
  return line.substr(begin, end - begin + 1);
}

std::string shown(const std::string& text) {
  return text.size() > 60 ? "'" + text.substr(0, 57) + "...'" : "'" + text + "'";
}

/// Parses whitespace-separated tokens; false when there are not exactly `count` of them.
bool splitTokens(const std::string& line, std::size_t count, std::vector<std::string>& out) {
  std::istringstream in(line);
  out.clear();
  std::string token;
  while (in >> token) out.push_back(token);
  return out.size() == count;
}

bool parseIndex(const std::string& token, long long& value) {
  std::size_t used = 0;
  try {
    value = std::stoll(token, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == token.size();
}

bool parseReal(const std::string& token, double& value) {
  std::size_t used = 0;
  try {
    value = std::stod(token, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == token.size() && std::isfinite(value);
}

[[noreturn]] void failAt(const std::string& name, int line, const std::string& message) {
  throw InputError(fmt::format("{}:{}: {}", name, line, message));
}

}  // namespace

SparseMatrixd readMatrixMarket(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in(path);
  if (!in || std::filesystem::is_directory(path)) {
    throw InputError(name + ": cannot open the Matrix Market file for reading");
  }
  std::string line;
  int line_number = 0;
  if (!std::getline(in, line)) failAt(name, 1, "empty file; expected a '%%MatrixMarket' header");
  line_number = 1;
  std::vector<std::string> header;
  splitTokens(lower(trimmed(line)), 0, header);
  if (header.size() != 5 || header[0] != "%%matrixmarket" || header[1] != "matrix") {
    failAt(name, 1,
           "expected the header '%%MatrixMarket matrix coordinate|array real general|symmetric', "
           "found " +
               shown(trimmed(line)));
  }
  const std::string& format = header[2];
  const std::string& field = header[3];
  const std::string& symmetry = header[4];
  if (format != "coordinate" && format != "array") {
    failAt(name, 1, "expected format 'coordinate' or 'array', found '" + format + "'");
  }
  if (field != "real" && field != "integer" && field != "double") {
    failAt(name, 1,
           "expected field 'real' (or 'integer'), found '" + field +
               "' (complex and pattern "
               "matrices are not structural matrices)");
  }
  if (symmetry != "general" && symmetry != "symmetric") {
    failAt(name, 1, "expected symmetry 'general' or 'symmetric', found '" + symmetry + "'");
  }
  const bool symmetric = symmetry == "symmetric";

  // Size line (after comments).
  std::vector<std::string> tokens;
  bool have_size = false;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string t = trimmed(line);
    if (t.empty() || t[0] == '%') continue;
    have_size = true;
    break;
  }
  if (!have_size) failAt(name, line_number, "missing the size line");
  const std::size_t size_tokens = format == "coordinate" ? 3 : 2;
  long long rows = 0;
  long long cols = 0;
  long long entries = 0;
  const std::string expected_size =
      format == "coordinate" ? "'rows columns entries'" : "'rows columns'";
  if (!splitTokens(trimmed(line), size_tokens, tokens) || !parseIndex(tokens[0], rows) ||
      !parseIndex(tokens[1], cols) || (format == "coordinate" && !parseIndex(tokens[2], entries)) ||
      rows < 1 || cols < 1 || entries < 0) {
    failAt(name, line_number,
           "expected the size line " + expected_size + " of positive integers, found " +
               shown(trimmed(line)));
  }
  if (symmetric && rows != cols) {
    failAt(name, line_number,
           fmt::format("a symmetric matrix must be square, found {} x {}", rows, cols));
  }
  if (rows > 100000000 || cols > 100000000) failAt(name, line_number, "matrix too large");
  if (format == "array") {
    entries = symmetric ? rows * (rows + 1) / 2 : rows * cols;
  }

  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(
      static_cast<std::size_t>(std::min<long long>(symmetric ? 2 * entries : entries, 10000000)));
  long long read = 0;
  long long array_row = 0;
  long long array_col = 0;
  while (read < entries && std::getline(in, line)) {
    ++line_number;
    const std::string t = trimmed(line);
    if (t.empty() || t[0] == '%') continue;
    long long i = 0;
    long long j = 0;
    double value = 0.0;
    if (format == "coordinate") {
      if (!splitTokens(t, 3, tokens) || !parseIndex(tokens[0], i) || !parseIndex(tokens[1], j) ||
          !parseReal(tokens[2], value)) {
        failAt(name, line_number,
               "expected an entry 'row column value' (integers, a finite number), "
               "found " +
                   shown(t));
      }
      if (i < 1 || i > rows || j < 1 || j > cols) {
        failAt(name, line_number,
               fmt::format("entry ({}, {}) is outside the {} x {} matrix", i, j, rows, cols));
      }
      --i;
      --j;
    } else {
      if (!splitTokens(t, 1, tokens) || !parseReal(tokens[0], value)) {
        failAt(name, line_number, "expected one finite number, found " + shown(t));
      }
      i = array_row;
      j = array_col;
      // Column-major; a symmetric array file holds the lower triangle, column by column.
      ++array_row;
      if (array_row >= rows) {
        ++array_col;
        array_row = symmetric ? array_col : 0;
      }
    }
    if (symmetric && j > i) {
      failAt(name, line_number,
             fmt::format("entry ({}, {}) is above the diagonal; a symmetric file "
                         "stores the lower triangle only",
                         i + 1, j + 1));
    }
    triplets.emplace_back(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j), value);
    if (symmetric && i != j) {
      triplets.emplace_back(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i), value);
    }
    ++read;
  }
  if (read < entries) {
    failAt(name, line_number, fmt::format("expected {} entries, found {}", entries, read));
  }
  while (std::getline(in, line)) {
    ++line_number;
    const std::string t = trimmed(line);
    if (t.empty() || t[0] == '%') continue;
    failAt(name, line_number,
           fmt::format("more entries than the {} announced, found {}", entries, shown(t)));
  }
  SparseMatrixd matrix(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  matrix.setFromTriplets(triplets.begin(), triplets.end());
  matrix.makeCompressed();
  return matrix;
}

void writeMatrixMarket(const std::filesystem::path& path, const SparseMatrixd& matrix,
                       bool symmetric) {
  std::vector<std::string> lines;
  for (Eigen::Index c = 0; c < matrix.outerSize(); ++c) {
    for (SparseMatrixd::InnerIterator it(matrix, c); it; ++it) {
      if (symmetric && it.col() > it.row()) continue;
      lines.push_back(fmt::format("{} {} {:.17g}\n", it.row() + 1, it.col() + 1, it.value()));
    }
  }
  std::string text = fmt::format("%%MatrixMarket matrix coordinate real {}\n",
                                 symmetric ? "symmetric" : "general");
  text += "% written by lvstab\n";
  text += fmt::format("{} {} {}\n", matrix.rows(), matrix.cols(), lines.size());
  for (const std::string& l : lines) text += l;
  io::writeFileAtomically(path, text);
}

}  // namespace lvstab::structure
