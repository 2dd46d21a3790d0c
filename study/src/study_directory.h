#pragma once
// Private to ezlift::study: the files of a Monte Carlo study directory and the filesystem
// helpers around them (monte_carlo_study.h has the public functions on directories).

#include <string>

#include "ezlift/study/monte_carlo_protocol.h"

namespace ezlift::study::detail {

inline std::string protocolPath(const std::string& dir) { return dir + "/protocol.json"; }
inline std::string filterPath(const std::string& dir) { return dir + "/filter.jsonl"; }
inline std::string trialsPath(const std::string& dir) { return dir + "/trials.jsonl"; }

bool isDirectory(const std::string& path);
bool exists(const std::string& path);
/// True when the directory holds nothing but (optionally) `ignored`.
bool isEmptyDirectory(const std::string& path, const std::string& ignored = "");
/// Creates `dir` (its parent must exist) and syncs its entry; InputError when it cannot.
void makeDirectory(const std::string& dir);
/// The text of protocol.json for a protocol and shard.
std::string directoryJson(const MonteCarloProtocol& p, const Shard& s);

}  // namespace ezlift::study::detail
