// lvstab — the measured element (element_measured_internal.h).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <filesystem>

#include "element_measured_internal.h"
#include "lvstab/core/numeric.h"
#include "lvstab/io/csv.h"
#include "lvstab/io/document.h"
#include "lvstab/propulsion/reader.h"

namespace lvstab::propulsion {

namespace {
// A table needs this many frequencies to be interpolated (and fitted).
constexpr std::size_t kMinimumMeasuredPoints = 4;
}  // namespace

namespace detail {

Coefficients ElementKind<MeasuredElement>::prepare(MeasuredElement& m,
                                                   const PrepareContext& /*context*/,
                                                   const std::string& w) {
  if (m.frequency_hz.size() < kMinimumMeasuredPoints ||
      m.transfer.size() != m.frequency_hz.size()) {
    throw InputError(fmt::format("{}: expected a table of at least {} frequencies, found {}", w,
                                 kMinimumMeasuredPoints, m.frequency_hz.size()));
  }
  for (std::size_t k = 0; k < m.frequency_hz.size(); ++k) {
    if (!(m.frequency_hz[k] >= 0.0) || !std::isfinite(m.frequency_hz[k]) ||
        (k > 0 && !(m.frequency_hz[k] > m.frequency_hz[k - 1]))) {
      throw InputError(fmt::format(
          "{}: frequencies must be finite, >= 0 and strictly increasing (row {})", w, k + 1));
    }
    if (!m.transfer[k].allFinite()) {
      throw InputError(fmt::format("{}: non-finite T at row {}", w, k + 1));
    }
  }
  return {};
}

Matrix2cd ElementKind<MeasuredElement>::tabulatedTransfer(const MeasuredElement& m, Complex s,
                                                          std::string_view prefix,
                                                          std::size_t index) {
  const double omega = s.imag();
  if (std::abs(s.real()) > kAxisTolerance * std::abs(s)) {
    throw MeasuredElementError(fmt::format(
        "{}[{}] (measured, {}) is known only on the imaginary axis s = j omega; "
        "R(s) was asked at s = {:.6g}{:+.6g}j. Use a method that works on the imaginary axis "
        "(the fast method or the refinement), or replace the table by a model element",
        prefix, index, m.source, s.real(), s.imag()));
  }
  const double f = std::abs(omega) / kTwoPi;
  const std::vector<double>& fr = m.frequency_hz;
  if (f < fr.front() || f > fr.back()) {
    throw MeasuredElementError(
        fmt::format("{}[{}] (measured, {}) is tabulated for {} .. {} Hz; R was asked at "
                    "{:.6g} Hz (no extrapolation)",
                    prefix, index, m.source, fr.front(), fr.back(), f));
  }
  std::size_t hi = static_cast<std::size_t>(std::upper_bound(fr.begin(), fr.end(), f) - fr.begin());
  if (hi >= fr.size()) hi = fr.size() - 1;
  const std::size_t lo = hi - 1;
  const double t = (f - fr[lo]) / (fr[hi] - fr[lo]);
  Matrix2cd value = (1.0 - t) * m.transfer[lo] + t * m.transfer[hi];
  if (omega < 0.0) value = value.conjugate().eval();
  return value;
}

void ElementKind<MeasuredElement>::leadingOrder(LeadingOrderBuilder& /*b*/,
                                                const MeasuredElement& element,
                                                const DuctMotion& /*motion*/) {
  throw MeasuredElementError(fmt::format(
      "the added mass lim R(s)/s is not defined with a measured element ({})", element.source));
}

void ElementKind<MeasuredElement>::stateSpace(StateStation& /*st*/,
                                              const MeasuredElement& /*element*/,
                                              const DuctMotion& /*motion*/,
                                              const std::string& tag) {
  throw InternalError(tag + ": a measured element has no state space (not lumped)");
}

std::optional<MeasuredElement> ElementKind<MeasuredElement>::read(const io::NodeView& e,
                                                                  const ReadContext& /*context*/) {
  const std::filesystem::path path = e.requiredFilePath("file");
  if (path.empty() || !std::filesystem::exists(path)) return std::nullopt;
  try {
    return readMeasuredTable(path.string());
  } catch (const InputError& error) {
    e.problemAt("file", error.what());
    return std::nullopt;
  }
}

}  // namespace detail

MeasuredElement readMeasuredTable(const std::string& path) {
  const io::CsvTable table = io::readCsv(path);
  static const char* const kColumns[] = {"frequency_hz", "re_T11", "im_T11", "re_T12", "im_T12",
                                         "re_T21",       "im_T21", "re_T22", "im_T22"};
  Eigen::Index col[9];
  for (int k = 0; k < 9; ++k) col[k] = table.columnIndex(kColumns[k]);
  const Eigen::Index rows = table.values.rows();
  if (static_cast<std::size_t>(rows) < kMinimumMeasuredPoints) {
    throw InputError(fmt::format(
        "{}: a measured element needs at least {} frequencies to be interpolated, found {}", path,
        kMinimumMeasuredPoints, rows));
  }
  MeasuredElement m;
  m.source = path;
  for (Eigen::Index r = 0; r < rows; ++r) {
    const double f = table.values(r, col[0]);
    if (f < 0.0) {
      throw InputError(
          fmt::format("{}: row {}: frequency_hz must be >= 0, found {}", path, r + 1, f));
    }
    if (r > 0 && !(f > m.frequency_hz.back())) {
      throw InputError(
          fmt::format("{}: row {}: frequency_hz must be strictly increasing, found {} after {}",
                      path, r + 1, f, m.frequency_hz.back()));
    }
    Matrix2cd t;
    t << Complex(table.values(r, col[1]), table.values(r, col[2])),
        Complex(table.values(r, col[3]), table.values(r, col[4])),
        Complex(table.values(r, col[5]), table.values(r, col[6])),
        Complex(table.values(r, col[7]), table.values(r, col[8]));
    m.frequency_hz.push_back(f);
    m.transfer.push_back(t);
  }
  return m;
}

}  // namespace lvstab::propulsion
