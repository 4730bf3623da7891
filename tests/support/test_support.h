// lvstab tests — shared helpers: paths, matrix comparison, running the program.
#pragma once

#include <complex>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Core>

namespace lvstab::testing {

/// A path inside the source tree, e.g. sourcePath("examples/stage1.yaml").
std::filesystem::path sourcePath(const std::string& relative);
/// A path inside tests/data/.
std::filesystem::path testDataPath(const std::string& relative);
/// A fresh, empty temporary directory for one test (removed at exit).
std::filesystem::path makeTempDir(const std::string& tag);
/// Writes text to a file and returns its path.
std::filesystem::path writeTextFile(const std::filesystem::path& path, const std::string& text);

enum class Tolerance { kAbsolute, kRelative };

/// |a - b| <= tol elementwise (absolute), or ||a - b||_max <= tol * max(||a||_max, ||b||_max)
/// (relative). On failure prints both matrices and the worst entry.
::testing::AssertionResult matricesNear(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b,
                                        double tol, Tolerance kind);
::testing::AssertionResult matricesNear(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                        double tol, Tolerance kind);
/// |a - b| <= tol * max(|a|, |b|, floor).
::testing::AssertionResult relativelyNear(std::complex<double> a, std::complex<double> b,
                                          double tol, double floor = 0.0);

/// The result of running build/lvstab.
struct ProgramRun {
  int exit_code = -1;
  std::string out;  ///< standard output
  std::string err;  ///< standard error
};
/// Runs the built program with the arguments (no shell interpretation of the arguments).
ProgramRun runLvstab(const std::vector<std::string>& args);

}  // namespace lvstab::testing
