// lvstab — the CSV files of `lvstab fit` (lvstab/fit/response_csv.h).
#include "lvstab/fit/response_csv.h"

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/io/csv.h"

namespace lvstab::fit {

VectorXcd readPolesCsv(const std::string& path) {
  const io::CsvTable table = io::readCsv(path);
  if (table.columns.size() != 2) {
    throw InputError(fmt::format(
        "{}: expected two columns (the real and imaginary parts of each pole, rad/s), found {}",
        path, table.columns.size()));
  }
  if (table.values.rows() == 0) throw InputError(path + ": expected at least one pole, found none");
  VectorXcd poles(table.values.rows());
  for (Eigen::Index k = 0; k < poles.size(); ++k) {
    poles[k] = Complex(table.values(k, 0), table.values(k, 1));
    if (!(poles[k].real() < 0.0)) {
      throw InputError(fmt::format("{}: row {}: expected a stable pole (real part < 0), found {}",
                                   path, k + 2, table.values(k, 0)));
    }
  }
  return poles;
}

FrequencyResponse readFrequencyResponseCsv(const std::string& path) {
  const io::CsvTable table = io::readCsv(path);
  const auto ncols = static_cast<Eigen::Index>(table.columns.size());
  if (ncols < 3 || ncols % 2 == 0) {
    throw InputError(fmt::format(
        "{}: expected the columns frequency_hz, re_1, im_1, re_2, im_2, ... (an odd number, at "
        "least 3), found {}",
        path, ncols));
  }
  if (table.columns[0] != "frequency_hz") {
    throw InputError(
        fmt::format("{}: column 1: expected 'frequency_hz', found '{}'", path, table.columns[0]));
  }
  const Eigen::Index entries = (ncols - 1) / 2;
  for (Eigen::Index e = 0; e < entries; ++e) {
    const std::string re = fmt::format("re_{}", e + 1);
    const std::string im = fmt::format("im_{}", e + 1);
    const std::string& found_re = table.columns[static_cast<std::size_t>(1 + 2 * e)];
    const std::string& found_im = table.columns[static_cast<std::size_t>(2 + 2 * e)];
    if (found_re != re || found_im != im) {
      throw InputError(
          fmt::format("{}: columns {} and {}: expected '{}' and '{}', found '{}' and '{}'", path,
                      2 + 2 * e, 3 + 2 * e, re, im, found_re, found_im));
    }
  }
  const Eigen::Index k = table.values.rows();
  MatrixXcd samples(k, entries);
  for (Eigen::Index e = 0; e < entries; ++e) {
    for (Eigen::Index i = 0; i < k; ++i) {
      samples(i, e) = Complex(table.values(i, 1 + 2 * e), table.values(i, 2 + 2 * e));
    }
  }
  try {
    return FrequencyResponse::fromHz(table.values.col(0), samples, 1, entries);
  } catch (const InputError& e) {
    // "sample N" is the N-th data row of the file.
    throw InputError(fmt::format("{}: {} (samples are numbered by data row)", path, e.what()));
  }
}

}  // namespace lvstab::fit
