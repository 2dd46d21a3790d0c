#include "ezlift/geometry/input_error.h"

#include <utility>

namespace ezlift {

InputError::InputError(std::string file, std::string field, std::string reason)
    : std::runtime_error(file + ": " + field + ": " + reason),
      file_(std::move(file)),
      field_(std::move(field)),
      reason_(std::move(reason)) {}

}  // namespace ezlift
