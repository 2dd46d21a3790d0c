#include "ezlift/geometry/input_error.h"

#include <utility>

#include "strict_json.h"  // detail::oneLine

namespace ezlift {

// Every part is made one line here, whoever throws: a JSON key or file name holding a newline
// (found by fuzzing: an "unknown key" error on the key "a\nb") must not break the one-line
// error contract.
InputError::InputError(std::string file, std::string field, std::string reason)
    : std::runtime_error(geometry::detail::oneLine(file) + ": " + geometry::detail::oneLine(field) + ": " +
                         geometry::detail::oneLine(reason)),
      file_(geometry::detail::oneLine(file)),
      field_(geometry::detail::oneLine(field)),
      reason_(geometry::detail::oneLine(reason)) {}

}  // namespace ezlift
