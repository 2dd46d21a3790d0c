#include "ezlift/io/input_error.h"

#include <cstdio>
#include <utility>

namespace ezlift::io {

std::string oneLine(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned>(c));
      out += buf;
    } else {
      out += ch;
    }
  }
  return out;
}

// Every part is made one line here, whoever throws: a JSON key or file name holding a newline
// (found by fuzzing: an "unknown key" error on the key "a\nb") must not break the one-line
// error contract.
InputError::InputError(std::string file, std::string field, std::string reason)
    : std::runtime_error(oneLine(file) + ": " + oneLine(field) + ": " + oneLine(reason)),
      file_(oneLine(file)),
      field_(oneLine(field)),
      reason_(oneLine(reason)) {}

[[noreturn]] void failInput(const std::string& file, const std::string& field, const std::string& reason) {
  throw InputError(file, field, reason);
}

}  // namespace ezlift::io
