#pragma once
/// \file input_error.h
/// The error type for bad user input, thrown by every reader and validator of ezlift.
/// (The process exit codes are the command line's, tools/cli/exit_code.h.)

#include <stdexcept>
#include <string>

namespace ezlift::io {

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

/// Makes any text safe for a one-line message: control characters become escapes (a newline a
/// backslash and 'n', another control byte a backslash, 'x' and two hex digits).
std::string oneLine(const std::string& s);

/// Throws InputError(file, field, reason) (whose constructor makes each part one line).
[[noreturn]] void failInput(const std::string& file, const std::string& field, const std::string& reason);

}  // namespace ezlift::io

namespace ezlift {
/// The project-wide name of io::InputError (every module throws it as ezlift::InputError).
using io::InputError;
}  // namespace ezlift
