// lvstab — JSON output helpers.
#pragma once

#include <complex>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "lvstab/core/status.h"

namespace lvstab::report {

/// [re, im].
nlohmann::json complexToJson(std::complex<double> z);

/// {"code", "detail", "message", "usable"} of a shared status (lvstab/core/status.h).
nlohmann::json statusJson(const Status& status);

/// Throws InternalError naming the JSON path of the first NaN or infinite number, so
/// that no NaN is ever written silently.
void requireFiniteNumbers(const nlohmann::json& value);

/// The document as text, indented by two spaces (as nlohmann's dump(2)), every floating-point
/// number in its shortest round-trip form (fmt's "{}": 0.1, never 0.10000000000000001; an
/// integral value keeps ".0" so that it reads back as a float; NaN and infinity become null,
/// as in nlohmann's dump: call requireFiniteNumbers first where that must not happen).
std::string jsonText(const nlohmann::json& value);

/// Checks the numbers are finite, then writes the document (indented, newline at the end)
/// whole or not at all (see io::writeFileAtomically).
void writeJsonFile(const std::filesystem::path& path, const nlohmann::json& value);

}  // namespace lvstab::report
