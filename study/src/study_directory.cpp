// A study directory: protocol.json, filter.jsonl and trials.jsonl (monte_carlo_study.h).
#include "study_directory.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "ezlift/io/input_error.h"
#include "ezlift/io/strict_json.h"
#include "ezlift/io/atomic_file.h"
#include "ezlift/io/text_file.h"
#include "ezlift/study/monte_carlo_records.h"
#include "ezlift/study/monte_carlo_study.h"
#include "ezlift/study/trials_file.h"

namespace ezlift::study {

using Json = nlohmann::json;

namespace {
constexpr const char* kFormat = "ezlift-montecarlo/1";
}  // namespace

namespace detail {

bool isDirectory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

bool isEmptyDirectory(const std::string& path, const std::string& ignored) {
  DIR* d = ::opendir(path.c_str());
  if (!d) return false;
  bool empty = true;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name != "." && name != ".." && name != ignored) {
      empty = false;
      break;
    }
  }
  ::closedir(d);
  return empty;
}

void makeDirectory(const std::string& dir) {
  if (isDirectory(dir)) return;
  if (::mkdir(dir.c_str(), 0755) != 0) {
    const int e = errno;  // before isDirectory's stat (ENOENT) overwrites it
    if (e == EEXIST && isDirectory(dir)) return;  // another process made it meanwhile
    if (e == EEXIST) throw InputError(dir, "(directory)", "exists and is not a directory");
    throw InputError(dir, "(directory)", std::string("cannot create: ") + std::strerror(e));
  }
  syncDirectoryOf(dir);  // the new directory's entry in its parent
}

std::string directoryJson(const MonteCarloProtocol& p, const Shard& s) {
  Json j;
  j["format"] = kFormat;
  j["protocol"] = Json::parse(protocolToJson(p));
  j["shard"] = shardToString(s);
  return j.dump(1) + "\n";
}

}  // namespace detail

using namespace detail;

void prepareStudyDirectory(const std::string& dir, const MonteCarloProtocol& protocol, const Shard& shard) {
  makeDirectory(dir);
  if (!exists(protocolPath(dir))) {
    checkStudyDirectory(dir, protocol, shard);  // results without a protocol
    io::writeFileAtomically(protocolPath(dir), directoryJson(protocol, shard));
    return;
  }
  checkStudyDirectory(dir, protocol, shard);
}

void checkStudyDirectory(const std::string& dir, const MonteCarloProtocol& protocol, const Shard& shard) {
  if (!exists(dir)) return;
  if (!isDirectory(dir)) throw InputError(dir, "(directory)", "exists and is not a directory");
  if (!exists(protocolPath(dir))) {
    if (exists(trialsPath(dir)) || exists(filterPath(dir))) {
      throw InputError(protocolPath(dir), "(file)", "missing, but the directory holds results: refusing to guess their protocol");
    }
    return;
  }
  const auto [stored, stored_shard] = readStudyDirectory(dir);
  const std::string diff = protocolDifference(stored, protocol);
  if (!diff.empty()) {
    throw InputError(protocolPath(dir), "protocol." + diff,
                     "differs from this command's (mixed protocols): rerun with the stored parameters or use another --out");
  }
  if (stored_shard.index != shard.index || stored_shard.count != shard.count) {
    throw InputError(protocolPath(dir), "shard",
                     "the directory holds shard " + shardToString(stored_shard) + ", not " + shardToString(shard));
  }
}

std::pair<MonteCarloProtocol, Shard> readStudyDirectory(const std::string& dir) {
  const std::string path = protocolPath(dir);
  if (!isDirectory(dir)) throw InputError(dir, "(directory)", "not a directory");
  return parseStudyDirectoryJson(io::readTextFile(path, 1 << 20), path);
}

std::pair<MonteCarloProtocol, Shard> parseStudyDirectoryJson(const std::string& text, const std::string& path) {
  const Json j = io::parseStrictJson(text, path);
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat) {
    throw InputError(path, "format", std::string("expected \"") + kFormat + "\"");
  }
  for (const auto& [k, v] : j.items()) {
    (void)v;
    if (k != "format" && k != "protocol" && k != "shard") throw InputError(path, k, "unknown key");
  }
  if (!j.contains("protocol") || !j["protocol"].is_object()) throw InputError(path, "protocol", "missing");
  if (!j.contains("shard") || !j["shard"].is_string()) throw InputError(path, "shard", "missing");
  MonteCarloProtocol p;
  try {
    p = protocolFromJson(j["protocol"].dump(), path);
  } catch (const InputError& e) {
    throw InputError(path, "protocol." + e.field(), e.reason());
  }
  Shard s;
  try {
    s = parseShard(j["shard"].get<std::string>());
  } catch (const InputError& e) {
    throw InputError(path, "shard", e.reason());
  }
  return {p, s};
}

StudyRecords readStudyRecords(const std::string& dir) {
  const auto [protocol, shard] = readStudyDirectory(dir);
  return parseStudyRecords(protocol, shard, readTrialsFile(filterPath(dir)).lines, filterPath(dir),
                           readTrialsFile(trialsPath(dir)).lines, trialsPath(dir));
}

std::vector<TrialRecord> readTrialRecords(const std::string& dir) { return readStudyRecords(dir).trials; }

std::vector<FilterRecord> readFilterRecords(const std::string& dir) { return readStudyRecords(dir).filters; }

}  // namespace ezlift::study
