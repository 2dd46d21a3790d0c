#include "decimal_list.h"

#include <cstdlib>
#include <regex>

#include "ezlift/io/input_error.h"

namespace ezlift::cli {

bool isDecimal(const std::string& text) {
  static const std::regex decimal(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  return std::regex_match(text, decimal);
}

std::vector<double> parseDecimalList(const std::string& text, const std::string& flag, const std::string& reason) {
  std::vector<double> out;
  std::size_t a = 0;
  while (true) {
    const std::size_t b = text.find(',', a);
    const std::string item = text.substr(a, b == std::string::npos ? std::string::npos : b - a);
    if (!isDecimal(item)) throw InputError("<argument>", flag, reason + ", got '" + text + "'");
    out.push_back(std::strtod(item.c_str(), nullptr));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return out;
}

}  // namespace ezlift::cli
