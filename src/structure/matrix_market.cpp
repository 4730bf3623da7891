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

/// Limits of what the reader accepts.
constexpr long long kMaxDimension = 100000000;        ///< rows or columns
constexpr long long kMaxReservedTriplets = 10000000;  ///< reserved up front, not a limit

/// The open file and the number of the line last read (for the messages).
struct MarketReader {
  std::string name;
  std::ifstream in;
  int line_number = 0;

  /// The next line that is not blank or a comment (trimmed); false at the end of the file.
  bool nextDataLine(std::string& text) {
    std::string line;
    while (std::getline(in, line)) {
      ++line_number;
      text = trimmed(line);
      if (text.empty() || text[0] == '%') continue;
      return true;
    }
    return false;
  }

  [[noreturn]] void fail(const std::string& message) const { failAt(name, line_number, message); }
};

struct MarketHeader {
  bool coordinate = true;  ///< else 'array'
  bool symmetric = false;
};

struct MarketSize {
  long long rows = 0;
  long long cols = 0;
  long long entries = 0;
};

/// Where the next value of an 'array' file goes (column-major).
struct ArrayCursor {
  long long row = 0;
  long long col = 0;
};

struct MarketEntry {
  long long i = 0;  ///< 0-based
  long long j = 0;
  double value = 0.0;
};

MarketHeader readHeader(MarketReader& reader) {
  const std::string& name = reader.name;
  std::string line;
  if (!std::getline(reader.in, line)) {
    failAt(name, 1, "empty file; expected a '%%MatrixMarket' header");
  }
  reader.line_number = 1;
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
  return MarketHeader{format == "coordinate", symmetry == "symmetric"};
}

/// The size line (after comments); an 'array' file's entry count follows from it.
MarketSize readSize(MarketReader& reader, const MarketHeader& header) {
  std::string t;
  if (!reader.nextDataLine(t)) reader.fail("missing the size line");
  const std::size_t size_tokens = header.coordinate ? 3 : 2;
  MarketSize size;
  const std::string expected_size = header.coordinate ? "'rows columns entries'" : "'rows columns'";
  std::vector<std::string> tokens;
  if (!splitTokens(t, size_tokens, tokens) || !parseIndex(tokens[0], size.rows) ||
      !parseIndex(tokens[1], size.cols) ||
      (header.coordinate && !parseIndex(tokens[2], size.entries)) || size.rows < 1 ||
      size.cols < 1 || size.entries < 0) {
    reader.fail("expected the size line " + expected_size + " of positive integers, found " +
                shown(t));
  }
  if (header.symmetric && size.rows != size.cols) {
    reader.fail(
        fmt::format("a symmetric matrix must be square, found {} x {}", size.rows, size.cols));
  }
  if (size.rows > kMaxDimension || size.cols > kMaxDimension) reader.fail("matrix too large");
  if (!header.coordinate) {
    size.entries = header.symmetric ? size.rows * (size.rows + 1) / 2 : size.rows * size.cols;
  }
  return size;
}

/// 'row column value' of a coordinate file, checked against the size.
MarketEntry coordinateEntry(const MarketReader& reader, const std::string& t,
                            const MarketSize& size) {
  std::vector<std::string> tokens;
  MarketEntry e;
  if (!splitTokens(t, 3, tokens) || !parseIndex(tokens[0], e.i) || !parseIndex(tokens[1], e.j) ||
      !parseReal(tokens[2], e.value)) {
    reader.fail(
        "expected an entry 'row column value' (integers, a finite number), "
        "found " +
        shown(t));
  }
  if (e.i < 1 || e.i > size.rows || e.j < 1 || e.j > size.cols) {
    reader.fail(fmt::format("entry ({}, {}) is outside the {} x {} matrix", e.i, e.j, size.rows,
                            size.cols));
  }
  --e.i;
  --e.j;
  return e;
}

/// One value of an array file at the cursor, which then moves on. Column-major; a symmetric
/// array file holds the lower triangle, column by column.
MarketEntry arrayEntry(const MarketReader& reader, const std::string& t, const MarketSize& size,
                       bool symmetric, ArrayCursor& cursor) {
  std::vector<std::string> tokens;
  MarketEntry e;
  if (!splitTokens(t, 1, tokens) || !parseReal(tokens[0], e.value)) {
    reader.fail("expected one finite number, found " + shown(t));
  }
  e.i = cursor.row;
  e.j = cursor.col;
  ++cursor.row;
  if (cursor.row >= size.rows) {
    ++cursor.col;
    cursor.row = symmetric ? cursor.col : 0;
  }
  return e;
}

/// The entry (and its mirror in a symmetric file) as triplets.
void addEntry(const MarketReader& reader, const MarketEntry& e, bool symmetric,
              std::vector<Eigen::Triplet<double>>& triplets) {
  if (symmetric && e.j > e.i) {
    reader.fail(
        fmt::format("entry ({}, {}) is above the diagonal; a symmetric file "
                    "stores the lower triangle only",
                    e.i + 1, e.j + 1));
  }
  triplets.emplace_back(static_cast<Eigen::Index>(e.i), static_cast<Eigen::Index>(e.j), e.value);
  if (symmetric && e.i != e.j) {
    triplets.emplace_back(static_cast<Eigen::Index>(e.j), static_cast<Eigen::Index>(e.i), e.value);
  }
}

std::vector<Eigen::Triplet<double>> readEntries(MarketReader& reader, const MarketHeader& header,
                                                const MarketSize& size) {
  std::vector<Eigen::Triplet<double>> triplets;
  const long long expected_triplets = header.symmetric ? 2 * size.entries : size.entries;
  triplets.reserve(
      static_cast<std::size_t>(std::min<long long>(expected_triplets, kMaxReservedTriplets)));
  long long read = 0;
  ArrayCursor cursor;
  std::string t;
  while (read < size.entries && reader.nextDataLine(t)) {
    const MarketEntry e = header.coordinate ? coordinateEntry(reader, t, size)
                                            : arrayEntry(reader, t, size, header.symmetric, cursor);
    addEntry(reader, e, header.symmetric, triplets);
    ++read;
  }
  if (read < size.entries) {
    reader.fail(fmt::format("expected {} entries, found {}", size.entries, read));
  }
  return triplets;
}

/// Nothing but blank lines and comments may follow the announced entries.
void expectEnd(MarketReader& reader, long long entries) {
  std::string t;
  if (reader.nextDataLine(t)) {
    reader.fail(fmt::format("more entries than the {} announced, found {}", entries, shown(t)));
  }
}

}  // namespace

SparseMatrixd readMatrixMarket(const std::filesystem::path& path) {
  MarketReader reader{path.string(), std::ifstream(path), 0};
  if (!reader.in || std::filesystem::is_directory(path)) {
    throw InputError(reader.name + ": cannot open the Matrix Market file for reading");
  }
  const MarketHeader header = readHeader(reader);
  const MarketSize size = readSize(reader, header);
  const std::vector<Eigen::Triplet<double>> triplets = readEntries(reader, header, size);
  expectEnd(reader, size.entries);
  SparseMatrixd matrix(static_cast<Eigen::Index>(size.rows), static_cast<Eigen::Index>(size.cols));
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
