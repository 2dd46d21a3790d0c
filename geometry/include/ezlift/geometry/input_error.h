#pragma once
/// \file input_error.h
/// The error type for bad user input, and ezlift's documented process exit codes.

#include <stdexcept>
#include <string>

namespace ezlift {

/// Process exit codes of the `ezlift` command (documented in the README and docs/cli.md).
enum ExitCode : int {
  kExitOk = 0,           ///< success (`plan`: solved)
  kExitInternal = 1,     ///< internal error (a bug; please report)
  kExitBadInput = 2,     ///< bad input or usage error
  kExitNoSolution = 3,   ///< `plan`: no solution within the budget
  kExitDisagreement = 4,  ///< `compare`: the mesh missed a collision the analytic check found
  kExitInvalidPath = 5,   ///< `verify`: the path fails verification
  kExitMissingDependency = 6  ///< `figures`, `plan --figure`: python3/matplotlib/numpy missing; `view`, `plan --view`: three.js or the viewer missing
};

/// Bad input: names the file (or "<default>", "<argument>"), the field (JSON-pointer-like path,
/// e.g. "zones[3].r_max") and the reason. what() is the one-line message
/// "FILE: FIELD: REASON" shown to the user: control characters in any part (a file name or a
/// JSON key holding a newline) are escaped (a newline becomes a backslash and 'n', a byte
/// without a short escape a backslash, 'x' and two hex digits), so it is always one line.
class InputError : public std::runtime_error {
 public:
  /// what() becomes "FILE: FIELD: REASON".
  InputError(std::string file, std::string field, std::string reason);
  /// The file (or "<default>", "<argument>", "<scenario>", ...).
  const std::string& file() const { return file_; }
  /// The field, JSON-path-like ("zones[3].r_max"), "(file)", "(json)" or a command-line option.
  const std::string& field() const { return field_; }
  /// Why the input is bad, one line.
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::string field_;
  std::string reason_;
};

}  // namespace ezlift
