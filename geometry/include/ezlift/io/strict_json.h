#pragma once
/// \file strict_json.h
/// The one JSON reader of ezlift (scenarios, path files, study and sweep files): strict parsing
/// whose every failure is an InputError naming the file, the field and the reason, and the
/// JSON-path spelling of fields used in those messages. Thread-safe (no shared state).

#include <cstddef>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

namespace ezlift::io {

/// Limits that stop pathological input while it is read, before a huge tree is built.
struct StrictJsonLimits {
  /// Deepest nesting of arrays and objects (ezlift's files nest 3 levels deep).
  std::size_t max_depth = 64;
  /// Most elements in any one array.
  std::size_t max_array_elements = std::numeric_limits<std::size_t>::max();
};

/// Parses `text` as one JSON value. Stricter than nlohmann's parser: a duplicate key, a number
/// beyond a double (1e400), trailing text after the value, nesting beyond `limits.max_depth` or
/// an array beyond `limits.max_array_elements` is an error. Throws InputError(source, FIELD,
/// REASON): FIELD is the JSON path of the offending value ("zones[3].r_max"), or "(json)" for a
/// syntax error, whose reason gives line and column.
nlohmann::json parseStrictJson(const std::string& text, const std::string& source,
                               const StrictJsonLimits& limits = {});

/// Reads the file `path` (readTextFile, at most `max_bytes`) and parses it with parseStrictJson,
/// the errors naming `path`.
nlohmann::json readStrictJsonFile(const std::string& path, const StrictJsonLimits& limits = {},
                                  std::size_t max_bytes = std::size_t{64} << 20);

/// The field of object member `key` at JSON path `path`, as messages name it:
/// childKey("zones[0]", "r_max") = "zones[0].r_max", childKey("", "goal") = "goal"; a key that is
/// not [A-Za-z0-9_]+ is quoted and escaped in brackets: childKey("", "") = "[\"\"]",
/// childKey("vehicle", "a b") = "vehicle[\"a b\"]".
std::string childKey(const std::string& path, const std::string& key);
/// The field of array element `i` at JSON path `path`: childIndex("zones", 3) = "zones[3]".
std::string childIndex(const std::string& path, std::size_t i);
/// A JSON path as a message's field: the path itself, "(root)" for the empty path.
std::string displayPath(const std::string& path);

}  // namespace ezlift::io
