// Merging the shards of a Monte Carlo study into one directory (monte_carlo_study.h).
#include <map>
#include <string>
#include <vector>

#include "ezlift/io/input_error.h"
#include "ezlift/io/atomic_file.h"
#include "ezlift/io/text_file.h"
#include "ezlift/study/monte_carlo_records.h"
#include "ezlift/study/monte_carlo_study.h"
#include "ezlift/study/trials_file.h"
#include "study_directory.h"

namespace ezlift::study {

using namespace detail;

MergeReport mergeStudies(const std::string& out, const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw InputError("<argument>", "DIR", "expected at least one study directory to merge");
  if (exists(out) && !(isDirectory(out) && isEmptyDirectory(out, "lock"))) {
    throw InputError(out, "(directory)", "exists and is not empty: merge into a new directory");
  }
  const auto [protocol, first_shard] = readStudyDirectory(dirs.front());
  std::map<int, std::string> shard_dirs;
  std::map<std::string, std::string> trial_source, filter_source;
  std::map<std::string, std::string> trial_lines, filter_lines;
  for (const auto& dir : dirs) {
    const auto [p, shard] = readStudyDirectory(dir);
    const std::string diff = protocolDifference(protocol, p);
    if (!diff.empty()) {
      throw InputError(protocolPath(dir), "protocol." + diff, "differs from " + protocolPath(dirs.front()) + " (mixed protocols)");
    }
    if (shard.count != first_shard.count) {
      throw InputError(protocolPath(dir), "shard", "shard " + shardToString(shard) + " does not match " + shardToString(first_shard) +
                                                       " of " + dirs.front());
    }
    if (!shard_dirs.emplace(shard.index, dir).second) {
      throw InputError(protocolPath(dir), "shard", "shard " + shardToString(shard) + " is also in " + shard_dirs[shard.index]);
    }
    // Every record checked against its directory's protocol and shard (monte_carlo_records.h).
    const StudyRecords records = parseStudyRecords(p, shard, readTrialsFile(filterPath(dir)).lines, filterPath(dir),
                                                   readTrialsFile(trialsPath(dir)).lines, trialsPath(dir));
    for (const auto& f : records.filters) filter_lines[filterKeyString(f.zones, f.scenario)] = filterToJsonLine(f);
    for (const auto& t : records.trials) {
      const std::string k = trialKeyString(t.key);
      if (trial_source.count(k)) throw InputError(trialsPath(dir), k, "trial also in " + trial_source[k]);
      trial_source[k] = dir;
      trial_lines[k] = trialToJsonLine(t);
    }
  }
  MergeReport report;
  for (int i = 0; i < first_shard.count; ++i) {
    if (!shard_dirs.count(i)) report.missing_shards.push_back(shardToString({i, first_shard.count}));
  }
  const std::vector<ScenarioRef> all = studyScenarios(protocol);
  std::string filters_text, trials_text;
  for (const auto& s : all) {
    const auto f = filter_lines.find(filterKeyString(s.zones, s.index));
    if (f != filter_lines.end()) {
      filters_text += f->second + "\n";
      ++report.filters;
    }
  }
  const std::vector<TrialKey> keys = studyTrials(protocol, all);
  report.expected_trials = keys.size();
  for (const auto& k : keys) {
    const auto t = trial_lines.find(trialKeyString(k));
    if (t != trial_lines.end()) {
      trials_text += t->second + "\n";
      ++report.trials;
    }
  }
  makeDirectory(out);
  // Two merges into one new directory: the second is refused instead of mixing its files in.
  const DirectoryLock lock(out);
  if (!isEmptyDirectory(out, "lock")) throw InputError(out, "(directory)", "exists and is not empty: merge into a new directory");
  if (!filters_text.empty()) io::writeFileAtomically(filterPath(out), filters_text);
  if (!trials_text.empty()) io::writeFileAtomically(trialsPath(out), trials_text);
  io::writeFileAtomically(protocolPath(out), directoryJson(protocol, Shard{}));
  return report;
}

}  // namespace ezlift::study
