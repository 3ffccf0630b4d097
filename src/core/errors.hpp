// Typed errors. Library code throws these; only the CLI maps them to messages
// and exit codes (see README "Exit codes").
#pragma once
#include "core/outcome.hpp"
#include <stdexcept>
#include <string>

namespace glp {

/// Bad input: malformed scene, a value GL would reject, bad usage. Exit code 2.
/// `where` names the file and the place (JSON path or line:column).
struct InputError : std::runtime_error {
  std::string file, where, reason;
  InputError(std::string file_, std::string where_, std::string reason_)
      : std::runtime_error(file_ + (where_.empty() ? "" : ": " + where_) + ": " + reason_),
        file(std::move(file_)), where(std::move(where_)), reason(std::move(reason_)) {}
};

/// A requested evaluator cannot run here (library missing, no context). Exit code 3.
struct BackendUnavailable : std::runtime_error {
  std::string backend;
  BackendUnavailable(std::string backend_, const std::string& reason)
      : std::runtime_error(backend_ + ": " + reason), backend(std::move(backend_)) {}
};

/// An evaluator failed while running (GL error, shader compile/link failure,
/// crash or timeout of the isolated worker).
struct BackendError : std::runtime_error {
  std::string backend;
  /// Fail (an error the evaluator reported), Crash (its process died of a signal or
  /// before reporting a result) or Timeout (killed at the deadline): set where the
  /// process's exit status is known, so nobody reads it out of the message.
  Outcome outcome = Outcome::Fail;
  BackendError(std::string backend_, const std::string& reason, Outcome outcome_ = Outcome::Fail)
      : std::runtime_error(backend_ + ": " + reason), backend(std::move(backend_)), outcome(outcome_) {}
};

}  // namespace glp
