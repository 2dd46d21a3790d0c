#pragma once
/// \file monte_carlo_records.h
/// Checking the records of a study directory against its protocol and shard, so that a summary,
/// a resume or a merge never counts a record that no run of that protocol could have written (a
/// duplicated line, a scenario outside the protocol, a negative length, a budget of another
/// protocol, records of another seed). Every check names the file, the line and the field:
/// InputError("DIR/trials.jsonl: line 7", "budgets.0.5.length", reason).
///
/// A valid directory holds at most one filter line per scenario and one trial line per trial,
/// each of a scenario of the protocol and the directory's shard, with the seeds, planners,
/// checkers and budget keys the protocol derives, values in range, and every trial's `feasible`
/// equal to its scenario's filter verdict (the full list: docs/montecarlo.md, "Every record is
/// checked against the protocol"). The torn last line of a killed run is not a record
/// (trials_file.h): it is ignored here, as on resume, where it is cut off and redone.
///
/// Threads: pure functions, safe from any number of threads.

#include <string>
#include <vector>

#include "ezlift/study/monte_carlo_protocol.h"
#include "ezlift/study/monte_carlo_trial.h"

namespace ezlift::study {

/// The checked records of a study directory.
struct StudyRecords {
  std::vector<FilterRecord> filters;  ///< filter.jsonl, in file order
  std::vector<TrialRecord> trials;    ///< trials.jsonl, in file order
};

/// Throws InputError(source, field, reason) unless `record` is a valid filter line of the
/// protocol's shard (see the file comment).
void checkFilterRecord(const MonteCarloProtocol& protocol, const Shard& shard, const FilterRecord& record,
                       const std::string& source);

/// Throws InputError(source, field, reason) unless `record` is a valid trial line of the
/// protocol's shard on its own (everything but the filter verdict, see the file comment).
/// `budget_indices` (indices into protocol.budgets; empty = all) are the budgets the record must
/// hold exactly: a run of a planner without the prefix property answers for one budget.
void checkTrialRecord(const MonteCarloProtocol& protocol, const Shard& shard, const TrialRecord& record,
                      const std::string& source, const std::vector<std::size_t>& budget_indices = {});

/// Parses and checks the complete lines of filter.jsonl and trials.jsonl (readTrialsFile's
/// lines): every record on its own, no scenario or trial twice, every trial's verdict that of its
/// scenario's filter line. Errors: InputError("PATH: line K", field, reason), K counted from 1.
StudyRecords parseStudyRecords(const MonteCarloProtocol& protocol, const Shard& shard,
                               const std::vector<std::string>& filter_lines, const std::string& filter_path,
                               const std::vector<std::string>& trial_lines, const std::string& trial_path);

}  // namespace ezlift::study
