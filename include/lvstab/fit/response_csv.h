// lvstab — reading the CSV files of `lvstab fit`: a sampled frequency response and a set of
// starting poles. Errors (InputError) name the file and the column or row.
#pragma once

#include <string>

#include "lvstab/core/eigen_types.h"
#include "lvstab/fit/frequency_response.h"

namespace lvstab::fit {

/// A sampled response: a header, then rows `frequency_hz, re_1, im_1, re_2, im_2, ...` (one
/// pair per matrix entry), read as a 1 x entries response. Samples are numbered by data row
/// in the errors.
FrequencyResponse readFrequencyResponseCsv(const std::string& path);

/// The poles of a `--poles` CSV: two columns, the real and imaginary parts in rad/s (header
/// `re [rad/s],im [rad/s]`, any names); complex poles with their conjugates; each stable
/// (real part < 0).
VectorXcd readPolesCsv(const std::string& path);

}  // namespace lvstab::fit
