#include "ezlift/io/strict_json.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <set>
#include <utility>
#include <vector>

#include "ezlift/io/input_error.h"
#include "ezlift/io/text_file.h"

namespace ezlift::io {

std::string childKey(const std::string& path, const std::string& key) {
  bool plain = !key.empty();
  for (const char c : key) {
    plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  }
  if (plain) return path.empty() ? key : path + "." + key;
  // Any other key (empty, spaces, dots, quotes, control characters: found by fuzzing) is
  // written as a quoted, escaped string in brackets, so the field stays unambiguous and on
  // one line: ["a b"], vehicle[""], zones[0]["x\ny"].
  std::string quoted = "[\"";
  for (const char ch : key) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      quoted += '\\';
      quoted += ch;
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      quoted += buf;
    } else {
      quoted += ch;
    }
  }
  return path + quoted + "\"]";
}
std::string childIndex(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}
std::string displayPath(const std::string& path) { return path.empty() ? "(root)" : path; }

namespace {

using Json = nlohmann::json;

/// Escapes every byte outside printable ASCII as \xNN.
std::string asciiOnly(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7f) {
      out += ch;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned>(c));
      out += buf;
    }
  }
  return out;
}

/// Longest parser detail quoted in a message (nlohmann quotes the whole last token).
constexpr std::size_t kMaxDetail = 200;

class StrictSax final : public nlohmann::json_sax<Json> {
 public:
  StrictSax(const std::string& source, const std::string& text, const StrictJsonLimits& limits)
      : source_(source), text_(text), limits_(limits) {}

  bool null() override { return put(Json(nullptr)); }
  bool boolean(bool v) override { return put(Json(v)); }
  bool number_integer(number_integer_t v) override { return put(Json(v)); }
  bool number_unsigned(number_unsigned_t v) override { return put(Json(v)); }
  bool number_float(number_float_t v, const string_t& /*text*/) override {
    if (!std::isfinite(v)) failInput(source_, displayPath(valuePath()), "number is not finite");
    return put(Json(v));
  }
  bool string(string_t& v) override { return put(Json(std::move(v))); }
  bool binary(binary_t& /*v*/) override {
    failInput(source_, displayPath(valuePath()), "binary values are not allowed");
  }
  bool start_object(std::size_t /*size*/) override { return open(Json::object()); }
  bool key(string_t& k) override {
    Frame& f = stack_.back();
    if (!f.keys.insert(k).second) failInput(source_, childKey(f.path, k), "duplicate key");
    f.pending_key = k;
    return true;
  }
  bool end_object() override {
    stack_.pop_back();
    return true;
  }
  bool start_array(std::size_t /*size*/) override { return open(Json::array()); }
  bool end_array() override {
    stack_.pop_back();
    return true;
  }
  bool parse_error(std::size_t position, const std::string& /*last_token*/,
                   const nlohmann::detail::exception& ex) override {
    std::string detail = ex.what();
    // Drop nlohmann's "[json.exception.parse_error.101] " tag and its own position prefix
    // ("parse error at line 1, column 2: "): the position is reported uniformly below.
    if (!detail.empty() && detail.front() == '[') {
      const auto p = detail.find("] ");
      if (p != std::string::npos) detail.erase(0, p + 2);
    }
    if (detail.rfind("parse error", 0) == 0) {
      const auto p = detail.find(": ");
      if (p != std::string::npos) detail.erase(0, p + 2);
    }
    detail = asciiOnly(detail);  // "last read: '...'" may hold invalid UTF-8 from the input
    if (detail.size() > kMaxDetail) detail = detail.substr(0, kMaxDetail) + "...";
    const std::string where = "line " + std::to_string(lineColumn(position).first) +
                              ", column " + std::to_string(lineColumn(position).second);
    if (ex.id == 406) {  // out_of_range: number overflow, e.g. 1e400
      failInput(source_, displayPath(valuePath()), "number out of range of a double at " + where);
    }
    failInput(source_, "(json)", "invalid JSON at " + where + ": " + detail);
  }

  Json take() { return std::move(root_); }

 private:
  struct Frame {
    Json* value;
    std::string path;
    std::set<std::string> keys;
    std::string pending_key;
  };

  /// The path of the value about to be stored.
  std::string valuePath() const {
    if (stack_.empty()) return "";
    const Frame& f = stack_.back();
    return f.value->is_object() ? childKey(f.path, f.pending_key)
                                : childIndex(f.path, f.value->size());
  }

  Json* insert(Json v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    Frame& f = stack_.back();
    if (f.value->is_object()) {
      Json& slot = (*f.value)[f.pending_key];
      slot = std::move(v);
      return &slot;
    }
    // Refuse a huge array while reading it, not after building its tree: a 40 MB scenario of
    // 10^6 zones took ~2 s to parse in Release and over a minute under ASan.
    if (f.value->size() >= limits_.max_array_elements) {
      // "zones" -> "too many zones", "segments" -> "too many segments", "a[3]" -> "entries".
      const std::size_t dot = f.path.find_last_of('.');
      std::string noun = dot == std::string::npos ? f.path : f.path.substr(dot + 1);
      if (noun.empty() || noun.back() == ']') noun = "entries";
      failInput(source_, displayPath(f.path),
                "too many " + noun + ": more than " + std::to_string(limits_.max_array_elements) + " (limit " +
                    std::to_string(limits_.max_array_elements) + ")");
    }
    f.value->push_back(std::move(v));
    return &f.value->back();
  }

  bool put(Json v) {
    insert(std::move(v));
    return true;
  }

  bool open(Json v) {
    std::string path = valuePath();
    if (stack_.size() >= limits_.max_depth) {
      failInput(source_, displayPath(path),
           "nesting deeper than " + std::to_string(limits_.max_depth) + " levels");
    }
    Json* p = insert(std::move(v));
    stack_.push_back(Frame{p, std::move(path), {}, {}});
    return true;
  }

  /// nlohmann's position: `position` characters were read, the last one being the offending
  /// one (one past the end at end of input). Line and column are 1-based as in its messages.
  std::pair<std::size_t, std::size_t> lineColumn(std::size_t position) const {
    std::size_t line = 1;
    std::size_t column = 0;
    for (std::size_t i = 0; i < position; ++i) {
      ++column;
      if (i < text_.size() && text_[i] == '\n') {
        ++line;
        column = 0;
      }
    }
    return {line, column};
  }

  const std::string& source_;
  const std::string& text_;
  const StrictJsonLimits limits_;
  Json root_;
  std::vector<Frame> stack_;
};

}  // namespace

Json parseStrictJson(const std::string& text, const std::string& source, const StrictJsonLimits& limits) {
  StrictSax sax(source, text, limits);
  const bool ok = Json::sax_parse(text, &sax, Json::input_format_t::json, /*strict=*/true,
                                  /*ignore_comments=*/false);
  if (!ok) failInput(source, "(json)", "invalid JSON");  // not reached: every failure throws
  return sax.take();
}

Json readStrictJsonFile(const std::string& path, const StrictJsonLimits& limits, std::size_t max_bytes) {
  return parseStrictJson(readTextFile(path, max_bytes), path, limits);
}

}  // namespace ezlift::io
