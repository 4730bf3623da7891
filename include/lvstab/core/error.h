// lvstab — error types shared by every module.
//
// Two tiers (see docs/architecture.md):
//  * invalid input (a model file, a command-line value, an argument out of its range)
//    throws one of the exceptions below, with a message that says where, what was
//    expected and what was found;
//  * a numerical outcome (no convergence, ill-conditioning) is never thrown: it is a
//    status in the solver's Summary, shown to the user.
#pragma once

#include <stdexcept>
#include <string>

namespace lvstab {

/// Invalid input: a malformed model file, a bad field, an argument out of range.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A model whose fields are individually valid but that is physically inconsistent
/// (e.g. an effective mass matrix that is not positive definite, a disconnected
/// structure). Reported, never silently solved.
class ModelInconsistencyError : public InputError {
 public:
  using InputError::InputError;
};

/// A broken internal invariant: a bug in lvstab, not a user error.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace lvstab
