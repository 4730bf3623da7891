#include "test_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

namespace lvstab::testing {

std::filesystem::path sourcePath(const std::string& relative) {
  return std::filesystem::path(LVSTAB_SOURCE_DIR) / relative;
}

std::filesystem::path testDataPath(const std::string& relative) {
  return std::filesystem::path(LVSTAB_SOURCE_DIR) / "tests" / "data" / relative;
}

std::filesystem::path makeTempDir(const std::string& tag) {
  std::string pattern =
      (std::filesystem::temp_directory_path() / ("lvstab-" + tag + "-XXXXXX")).string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (mkdtemp(buffer.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return std::filesystem::path(buffer.data());
}

std::filesystem::path writeTextFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return path;
}

namespace {
template <typename Matrix>
::testing::AssertionResult compare(const Matrix& a, const Matrix& b, double tol, Tolerance kind) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "sizes differ: " << a.rows() << "x" << a.cols()
                                         << " vs " << b.rows() << "x" << b.cols();
  }
  double scale = 1.0;
  if (kind == Tolerance::kRelative) {
    scale = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
    if (scale == 0.0) scale = 1.0;
  }
  double worst = 0.0;
  Eigen::Index wr = 0;
  Eigen::Index wc = 0;
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    for (Eigen::Index c = 0; c < a.cols(); ++c) {
      const double d = std::abs(a(r, c) - b(r, c));
      if (!(d <= worst)) {
        worst = d;
        wr = r;
        wc = c;
      }
    }
  }
  if (worst <= tol * scale) return ::testing::AssertionSuccess();
  std::ostringstream msg;
  msg.precision(17);
  msg << "matrices differ: worst |a-b| = " << worst << " at (" << wr << "," << wc << "), allowed "
      << tol * scale << (kind == Tolerance::kRelative ? " (relative)" : " (absolute)")
      << "\n a = \n"
      << a << "\n b = \n"
      << b;
  return ::testing::AssertionFailure() << msg.str();
}
}  // namespace

::testing::AssertionResult matricesNear(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b,
                                        double tol, Tolerance kind) {
  return compare(a, b, tol, kind);
}

::testing::AssertionResult matricesNear(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                        double tol, Tolerance kind) {
  return compare(a, b, tol, kind);
}

::testing::AssertionResult relativelyNear(std::complex<double> a, std::complex<double> b,
                                          double tol, double floor) {
  const double scale = std::max({std::abs(a), std::abs(b), floor});
  const double d = std::abs(a - b);
  if (d <= tol * scale) return ::testing::AssertionSuccess();
  std::ostringstream msg;
  msg.precision(17);
  msg << a << " vs " << b << ": |a-b| = " << d << " > " << tol << " * " << scale;
  return ::testing::AssertionFailure() << msg.str();
}

ProgramRun runLvstab(const std::vector<std::string>& args) {
  const std::filesystem::path program = std::filesystem::path(LVSTAB_BINARY_DIR) / "lvstab";
  const std::filesystem::path dir = makeTempDir("run");
  const std::filesystem::path out_path = dir / "stdout";
  const std::filesystem::path err_path = dir / "stderr";
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* out = std::fopen(out_path.c_str(), "wb");
    FILE* err = std::fopen(err_path.c_str(), "wb");
    if (out == nullptr || err == nullptr) _exit(127);
    dup2(fileno(out), STDOUT_FILENO);
    dup2(fileno(err), STDERR_FILENO);
    std::vector<std::string> argv_strings{program.string()};
    argv_strings.insert(argv_strings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& s : argv_strings) argv.push_back(s.data());
    argv.push_back(nullptr);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ProgramRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream out(out_path);
  std::ifstream err(err_path);
  std::stringstream o;
  std::stringstream e;
  o << out.rdbuf();
  e << err.rdbuf();
  run.out = o.str();
  run.err = e.str();
  std::filesystem::remove_all(dir);
  return run;
}

}  // namespace lvstab::testing
