#pragma once
/// \file decimal_list.h
/// Numbers on the command line: plain decimal notation only (std::strtod and CLI11 also read
/// hex such as 0x1p-3, "inf" and "nan", which no option of ezlift means to accept).

#include <string>
#include <vector>

namespace ezlift::cli {

/// True when `text` is one number in plain decimal notation: [-+]digits[.digits][e[-+]digits].
bool isDecimal(const std::string& text);

/// "0.8,1,1.2" → {0.8, 1, 1.2}. Throws InputError("<argument>", flag, reason + ", got 'TEXT'")
/// unless every comma-separated item isDecimal (an empty item or list included).
std::vector<double> parseDecimalList(const std::string& text, const std::string& flag, const std::string& reason);

}  // namespace ezlift::cli
