#pragma once
// Forwarding header for planner/src/monte_carlo_protocol.cpp (to be converted to
// ezlift/io/strict_json.h with the study module, issue 15): the strict JSON reader is the I/O
// layer's now. Delete this file once nothing includes "strict_json.h".
#include "ezlift/io/input_error.h"
#include "ezlift/io/strict_json.h"

namespace ezlift::geometry::detail {
using io::childIndex;
using io::childKey;
using io::displayPath;
using io::failInput;
using io::oneLine;
using io::parseStrictJson;
using io::StrictJsonLimits;
}  // namespace ezlift::geometry::detail
