// lvstab — the one result contract shared by every solver.
//
// Every solver result (fit, order search, modes, direct, fast, exact, pogo, flight) has
//
//   [[nodiscard]] lvstab::Status outcome() const;   // code, detail, message, isUsable()
//   [[nodiscard]] std::string briefReport() const;  // one line
//   [[nodiscard]] std::string fullReport() const;   // several lines
//
// which the SolverResult concept below checks (tests/core/result_contract_test.cpp asserts it
// for each result type). The module's own enum (PogoStatus, ModalStatus, ...) stays as the
// detailed code; `Status::detail()` names it, `Status::code()` says what it means for a user:
//
//   code            usable   exit code of the command line
//   kOk             yes      0
//   kWarning        yes      0   (read the message: e.g. completeness not provable)
//   kTargetNotMet   yes      3   (the result is what it says, but not what was asked)
//   kIncomplete     no       3   (e.g. the root count does not match)
//   kNotConverged   no       3
//   kFailed         no       3
//
// The command line maps codes to exit codes in one place (apps/lvstab/command_registry.cpp).
//
//   const lvstab::Status status = result.outcome();
//   if (!status.isUsable()) std::cerr << status.briefReport() << "\n";
#pragma once

#include <concepts>
#include <string>

namespace lvstab {

enum class StatusCode { kOk, kWarning, kTargetNotMet, kIncomplete, kNotConverged, kFailed };

/// "ok", "warning", "target not met", "incomplete", "not converged", "failed".
const char* toString(StatusCode code);

class Status {
 public:
  Status() = default;  ///< ok
  Status(StatusCode code, std::string detail, std::string message = {});
  /// Ok with the module's name of its success (e.g. "converged", "complete").
  static Status success(std::string detail = "ok");

  [[nodiscard]] StatusCode code() const { return code_; }
  /// The module's own status name (e.g. "count mismatch", "max iterations").
  [[nodiscard]] const std::string& detail() const { return detail_; }
  /// Why, in words (empty when there is nothing to say).
  [[nodiscard]] const std::string& message() const { return message_; }
  [[nodiscard]] bool ok() const { return code_ == StatusCode::kOk; }
  /// The result can be used as reported (its numbers are what the report says).
  [[nodiscard]] bool isUsable() const;
  /// "incomplete (count mismatch): the argument principle counts 7 roots, 6 found".
  [[nodiscard]] std::string briefReport() const;
  /// The more severe of the two (this one on a tie); messages are kept.
  [[nodiscard]] Status worse(const Status& other) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string detail_ = "ok";
  std::string message_;
};

/// What every solver result provides (see the file comment).
template <class Result>
concept SolverResult = requires(const Result& r) {
  { r.outcome() } -> std::same_as<Status>;
  { r.briefReport() } -> std::convertible_to<std::string>;
  { r.fullReport() } -> std::convertible_to<std::string>;
};

}  // namespace lvstab
