// The Monte Carlo study (study/monte_carlo_study.h): running, resuming, merging, locking, failed
// units, feasibility modes. Its parts have files of their own: test_monte_carlo_protocol,
// _trial, _records, _summary and test_trials_file.cpp (all one program, test_monte_carlo).
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <string>

#include <gtest/gtest.h>

#include "ezlift/io/input_error.h"
#include "ezlift/study/monte_carlo_records.h"
#include "ezlift/study/monte_carlo_study.h"
#include "ezlift/study/monte_carlo_summary.h"
#include "ezlift/study/trials_file.h"
#include "study/monte_carlo_test_support.h"

using namespace ezlift;
using namespace ezlift::planner;
using namespace ezlift::study;
using namespace ezlift::study_test;

TEST(MonteCarloStudy, MergeRefusesMixedProtocolsAndDuplicateShards) {
  const std::string base = tempDir("merge");
  ASSERT_EQ(::mkdir(base.c_str(), 0755), 0);
  const MonteCarloProtocol p = smallProtocol();
  MonteCarloProtocol q = p;
  q.seed = 7;
  prepareStudyDirectory(base + "/a", p, {0, 2});
  prepareStudyDirectory(base + "/b", p, {1, 2});
  prepareStudyDirectory(base + "/c", q, {1, 2});
  prepareStudyDirectory(base + "/d", p, {0, 2});
  EXPECT_THROW(mergeStudies(base + "/m1", {base + "/a", base + "/c"}), InputError);
  EXPECT_THROW(mergeStudies(base + "/m2", {base + "/a", base + "/d"}), InputError);
  EXPECT_THROW(prepareStudyDirectory(base + "/a", q, {0, 2}), InputError);  // resume with another protocol
  EXPECT_THROW(prepareStudyDirectory(base + "/a", p, {1, 2}), InputError);  // or another shard
  const MergeReport r = mergeStudies(base + "/m3", {base + "/a", base + "/b"});
  EXPECT_EQ(r.trials, 0u);
  EXPECT_EQ(r.expected_trials, 12u);
  EXPECT_TRUE(r.missing_shards.empty());
  EXPECT_THROW(mergeStudies(base + "/m3", {base + "/a", base + "/b"}), InputError);  // output not empty
  writeFile(base + "/a/protocol.json", "{\"format\": \"ezlift-montecarlo/1\", \"protocol\": {\"zones\": [4]}, \"shard\": \"0/2\"}");
  EXPECT_THROW(readStudyDirectory(base + "/a"), InputError);
  std::system(("rm -rf '" + base + "'").c_str());
}

TEST(MonteCarloStudy, FailedUnitsAreRecordedOrRetriedNeverGuessed) {
  const std::string dir = tempDir("failures");
  MonteCarloProtocol p = smallProtocol();
  p.zones = {4};
  p.scenarios = 2;
  p.planners = {"rrtstar"};
  const WorkExecutor real = inProcessExecutor(p);
  StudyOptions o;
  o.dir = dir;
  o.jobs = 2;
  // Scenario 0's reference run crashes; scenario 1's trial prints garbage.
  o.executor = [&](const WorkUnit& u) -> std::string {
    if (u.kind == WorkUnit::Kind::kFilter && u.scenario == 0) throw std::runtime_error("killed by signal 6");
    if (u.kind == WorkUnit::Kind::kFilter) {  // a valid verdict (checked against the protocol)
      return filterToJsonLine(filterRecord(p, u.zones, u.scenario, true, 1.5));
    }
    return "not json";
  };
  StudyReport r = runStudy(p, o);
  EXPECT_EQ(r.trials_total, 2u);
  EXPECT_EQ(r.trials_left, 1u);   // scenario 0: feasibility unknown, its trial not run
  EXPECT_EQ(r.trials_run, 1u);    // scenario 1: the failed trial is recorded
  EXPECT_EQ(r.failed_units, 2u);
  auto trials = readTrialRecords(dir);
  ASSERT_EQ(trials.size(), 1u);
  EXPECT_EQ(trials[0].key.scenario, 1);
  EXPECT_FALSE(trials[0].error.empty());
  EXPECT_FALSE(trials[0].budgets[0].second.solved);
  EXPECT_EQ(readFilterRecords(dir).size(), 1u);
  // A resume with a working executor retries the reference run and runs the missing trial only.
  o.executor = real;
  r = runStudy(p, o);
  EXPECT_EQ(r.trials_already_done, 1u);
  EXPECT_EQ(r.trials_run, 1u);
  EXPECT_EQ(r.trials_left, 0u);
  trials = readTrialRecords(dir);
  ASSERT_EQ(trials.size(), 2u);
  EXPECT_EQ(trials[1].key.scenario, 0);
  EXPECT_EQ(readFilterRecords(dir).size(), 2u);
  std::system(("rm -rf '" + dir + "'").c_str());
}

// Issue 21 (11): `montecarlo summary` (readStudyRecords) and a resume refuse such a directory the
// same way; a torn last line from a killed run stays tolerated.
TEST(MonteCarloStudy, SummaryAndResumeRefuseInvalidRecords) {
  const std::string dir = tempDir("invalid");
  MonteCarloProtocol p = smallProtocol();
  p.zones = {4};
  p.scenarios = 2;
  p.planners = {"rrtstar"};
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  prepareStudyDirectory(dir, p, {});
  const std::string filters = filterToJsonLine(validFilter(p, 4, 0, true)) + "\n" + filterToJsonLine(validFilter(p, 4, 1, true)) + "\n";
  const std::string trial = trialToJsonLine(validTrial(p, 4, 0, "rrtstar", true));
  writeFile(dir + "/filter.jsonl", filters);
  writeFile(dir + "/trials.jsonl", trial + "\n" + trial.substr(0, 40));  // torn last line: fine
  EXPECT_EQ(readStudyRecords(dir).trials.size(), 1u);
  writeFile(dir + "/trials.jsonl", trial + "\n" + trial + "\n");
  StudyOptions o;
  o.dir = dir;
  o.executor = [](const WorkUnit&) -> std::string {
    ADD_FAILURE() << "a refused directory ran a unit";
    return "";
  };
  for (int attempt = 0; attempt < 2; ++attempt) {
    try {
      if (attempt == 0) {
        readStudyRecords(dir);
      } else {
        runStudy(p, o);
      }
      ADD_FAILURE() << "duplicate trial accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), dir + "/trials.jsonl: line 2") << e.what();
      EXPECT_EQ(e.field(), "(record)") << e.what();
    }
  }
  EXPECT_EQ(readFile(dir + "/trials.jsonl"), trial + "\n" + trial + "\n");  // left as it was
  std::system(("rm -rf '" + dir + "'").c_str());
}

// Issue 21 (4): the protocol was written before the lock was taken, so a second run of another
// protocol overwrote protocol.json under the first one's workers. Now a run that cannot take the
// lock writes nothing, whatever its protocol; the directory stays the holder's.
TEST(MonteCarloStudy, TheLockIsTakenBeforeAnythingIsWritten) {
  const std::string dir = tempDir("lock");
  const MonteCarloProtocol p = smallProtocol();
  MonteCarloProtocol q = p;
  q.zones = {8};
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  StudyOptions o;
  o.dir = dir;
  o.executor = [](const WorkUnit&) -> std::string {
    ADD_FAILURE() << "a refused run ran a unit";
    return "";
  };
  const auto expectLockRefused = [&](const MonteCarloProtocol& protocol) {
    try {
      runStudy(protocol, o);
      ADD_FAILURE() << "a second run was let in";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "(lock)") << e.what();
      EXPECT_NE(e.reason().find("pid " + std::to_string(::getpid())), std::string::npos) << e.what();
    }
  };
  {
    const DirectoryLock holder(dir);  // the first run
    expectLockRefused(q);
    struct stat st {};
    EXPECT_NE(::stat((dir + "/protocol.json").c_str(), &st), 0) << "the refused run wrote protocol.json";
    prepareStudyDirectory(dir, p, {});  // the holder's protocol
    const std::string before = readFile(dir + "/protocol.json");
    expectLockRefused(q);
    expectLockRefused(p);  // the same protocol at the same time: refused too (no waiting)
    EXPECT_EQ(readFile(dir + "/protocol.json"), before);
    EXPECT_NE(::stat((dir + "/trials.jsonl").c_str(), &st), 0);
    // A merge into a directory another process is using is refused as well.
    const std::string out = dir + "/merged";
    ASSERT_EQ(::mkdir(out.c_str(), 0755), 0);
    const DirectoryLock merging(out);
    try {
      mergeStudies(out, {dir});
      ADD_FAILURE() << "merge into a locked directory";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "(lock)") << e.what();
    }
  }
  // Afterwards the other protocol is refused by the stored one, never mixed in.
  try {
    runStudy(q, o);
    ADD_FAILURE() << "mixed protocols";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "protocol.zones") << e.what();
  }
  std::system(("rm -rf '" + dir + "'").c_str());
}

// Issue 21 (12): a failing mkdir reported the errno of a later stat ("No such file or
// directory" for a read-only parent). Every failing call reports its own errno.
TEST(MonteCarloStudy, ErrorsReportTheFailingCallsOwnErrno) {
  const std::string base = tempDir("errno");
  ASSERT_EQ(::mkdir(base.c_str(), 0755), 0);
  StudyOptions o;
  o.executor = [](const WorkUnit&) -> std::string { return ""; };
  const auto expectError = [&](const std::string& dir, const std::string& reason) {
    o.dir = dir;
    try {
      runStudy(smallProtocol(), o);
      ADD_FAILURE() << dir << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
    }
  };
  writeFile(base + "/file", "x");
  expectError(base + "/file", "exists and is not a directory");
  expectError(base + "/file/sub", "Not a directory");
  if (::geteuid() != 0) {  // root passes permission bits (the CLI test drops to nobody for this)
    ASSERT_EQ(::mkdir((base + "/ro").c_str(), 0555), 0);
    expectError(base + "/ro/study", "cannot create: Permission denied");
    ASSERT_EQ(::mkdir((base + "/ro2").c_str(), 0755), 0);
    writeFile(base + "/ro2/trials.jsonl", "");
    ASSERT_EQ(::chmod((base + "/ro2/trials.jsonl").c_str(), 0), 0);
    EXPECT_THROW(readTrialsFile(base + "/ro2/trials.jsonl"), InputError);  // was: silently no records
  }
  // Not a regular file: an error, not an empty study.
  ASSERT_EQ(::mkdir((base + "/d.jsonl").c_str(), 0755), 0);
  EXPECT_THROW(readTrialsFile(base + "/d.jsonl"), InputError);
  std::system(("chmod -R u+rwx '" + base + "'; rm -rf '" + base + "'").c_str());
}

TEST(MonteCarloStudy, AnySolvedFeasibilityKeepsScenariosTheReferenceRunMissed) {
  for (const Feasibility mode : {Feasibility::kAnySolved, Feasibility::kReference}) {
    const bool any = mode == Feasibility::kAnySolved;
    const std::string dir = tempDir(any ? "any_solved" : "reference");
    MonteCarloProtocol p = smallProtocol();
    p.zones = {4};
    p.scenarios = 1;
    p.budgets = parseBudgets("2000", p.unit);
    p.planners = {"connect-rrtstar"};
    p.feasibility = mode;
    const WorkExecutor real = inProcessExecutor(p);
    StudyOptions o;
    o.dir = dir;
    o.executor = [&](const WorkUnit& u) -> std::string {
      if (u.kind != WorkUnit::Kind::kFilter) return real(u);
      return filterToJsonLine(filterRecord(p, u.zones, u.scenario, false));  // the reference run "misses" it
    };
    runStudy(p, o);
    const StudyRecords records = readStudyRecords(dir);  // every record re-checked on reading
    ASSERT_EQ(records.trials.size(), 1u);
    const TrialRecord& t = records.trials.front();
    EXPECT_FALSE(t.feasible);  // the reference run's verdict, whatever the mode
    EXPECT_EQ(t.planned, any);
    ASSERT_EQ(t.budgets.size(), 1u);
    EXPECT_EQ(t.budgets.front().second.solved, any) << t.message;
    const StudySummary s = summarizeStudy(p, records.trials, records.filters, Shard{});
    EXPECT_EQ(s.per_zone_count.front().infeasible, any ? 0u : 1u);
    ASSERT_EQ(s.rows.size(), 1u);
    EXPECT_EQ(s.rows.front().feasible, any ? 1u : 0u);
    EXPECT_EQ(s.rows.front().solved, any ? 1u : 0u);
    EXPECT_EQ(protocolFromJson(protocolToJson(p), "protocol").feasibility, mode);
    // The records' rules follow the mode: under any_solved every trial is planned.
    TrialRecord unplanned = t;
    unplanned.planned = false;
    unplanned.budgets.front().second = BudgetOutcome{};
    if (any) {
      EXPECT_THROW(checkTrialRecord(p, Shard{}, unplanned, "t"), InputError);
    } else {
      EXPECT_NO_THROW(checkTrialRecord(p, Shard{}, unplanned, "t"));
    }
    std::system(("rm -rf '" + dir + "'").c_str());
  }
  // A protocol.json written before the key existed is read as the paper's protocol.
  MonteCarloProtocol p = smallProtocol();
  std::string text = protocolToJson(p);
  EXPECT_EQ(text.find("feasibility"), std::string::npos);
  EXPECT_EQ(protocolFromJson(text, "protocol").feasibility, Feasibility::kReference);
  text.insert(text.size() - 1, ",\"feasibility\":\"sometimes\"");
  EXPECT_THROW(protocolFromJson(text, "protocol"), InputError);
}

TEST(MonteCarloStudy, ThreadCountsRunSideBySideAndResumeOnlyUnchanged) {
  const std::string dir = tempDir("threads");
  MonteCarloProtocol p = smallProtocol();
  p.zones = {4};
  p.scenarios = 2;
  p.budgets = parseBudgets("200", p.unit);
  p.planners = {"rrtconnect"};
  p.filter_planner = "rrtconnect";
  p.feasibility = Feasibility::kAnySolved;
  p.threads = {1, 2};
  StudyOptions o;
  o.dir = dir;
  o.executor = inProcessExecutor(p);
  const StudyReport r = runStudy(p, o);
  EXPECT_EQ(r.trials_run, 4u);
  const StudyRecords records = readStudyRecords(dir);
  ASSERT_EQ(records.trials.size(), 4u);
  std::size_t two = 0;
  for (const auto& t : records.trials) two += t.key.threads == 2 ? 1 : 0;
  EXPECT_EQ(two, 2u);
  EXPECT_NE(readFile(dir + "/protocol.json").find("\"threads\""), std::string::npos);
  EXPECT_EQ(readStudyDirectory(dir).first.threads, p.threads);
  const StudySummary s = summarizeStudy(p, records.trials, records.filters, Shard{});
  EXPECT_EQ(s.trials_expected, 4u);
  ASSERT_EQ(s.rows.size(), 2u);  // threads 1 and 2 side by side
  EXPECT_EQ(s.rows[0].threads, 1u);
  EXPECT_EQ(s.rows[1].threads, 2u);
  EXPECT_EQ(s.rows[0].feasible, 2u);
  EXPECT_EQ(s.rows[1].feasible, 2u);
  EXPECT_EQ(s.rows[1].solved, 2u);  // rrtconnect finds these at 200 iterations, 2 searches or 1
  EXPECT_NE(summaryTable(s).find("rrtconnect:t2"), std::string::npos);
  EXPECT_NE(summaryCsv(s).find("\n4,rrtconnect:t2,analytic,200,"), std::string::npos) << summaryCsv(s);
  bool named = false;
  for (const auto& [name, text] : omplBenchmarkLogs(s, records.trials, "h")) named = named || text.find("rrtconnect_t2_analytic\n") != std::string::npos;
  EXPECT_TRUE(named);
  EXPECT_EQ(runStudy(p, o).trials_run, 0u);  // same threads: nothing to do
  MonteCarloProtocol q = p;
  q.threads = {1};
  try {
    runStudy(q, o);
    FAIL() << "resumed with other thread counts";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("threads"), std::string::npos) << e.what();
  }
  std::system(("rm -rf '" + dir + "'").c_str());
}

namespace {

/// smallProtocol() (budgets 100, 300) cut to N = 4, three scenarios, rrtconnect with 1 and 2
/// threads side by side.
MonteCarloProtocol threeScenariosOneAndTwoThreads() {
  MonteCarloProtocol p = smallProtocol();
  p.zones = {4};
  p.scenarios = 3;
  p.planners = {"rrtconnect"};
  p.threads = {1, 2};
  return p;
}

}  // namespace

TEST(MonteCarloStudy, AKThreadTrialTakesKOfTheJobs) {
  const std::string dir = tempDir("thread_cores");
  const MonteCarloProtocol p = threeScenariosOneAndTwoThreads();
  std::mutex m;
  unsigned int in_flight = 0, most = 0;
  StudyOptions o;
  o.dir = dir;
  o.jobs = 2;
  o.executor = [&](const WorkUnit& u) -> std::string {
    const unsigned int cores = u.kind == WorkUnit::Kind::kTrial ? u.threads : 1;
    {
      std::lock_guard<std::mutex> lk(m);
      in_flight += cores;
      most = std::max(most, in_flight);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::string line;
    if (u.kind == WorkUnit::Kind::kFilter) {
      line = filterToJsonLine(validFilter(p, u.zones, u.scenario, true));
    } else {
      TrialRecord t = validTrial(p, u.zones, u.scenario, u.planner, true);
      t.key.threads = u.threads;
      line = trialToJsonLine(t);
    }
    std::lock_guard<std::mutex> lk(m);
    in_flight -= cores;
    return line;
  };
  EXPECT_EQ(runStudy(p, o).trials_run, 6u);
  EXPECT_EQ(most, 2u);  // never more cores than --jobs: a 2-thread trial runs alone
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(MonteCarloStudy, ReferenceRunsOnlyDecidesFeasibilityAndLeavesTheTrials) {
  const std::string dir = tempDir("reference_runs_only");
  const MonteCarloProtocol p = threeScenariosOneAndTwoThreads();
  std::mutex m;
  std::size_t filters = 0, trials = 0;
  StudyOptions o;
  o.dir = dir;
  o.jobs = 2;
  o.executor = [&](const WorkUnit& u) -> std::string {
    std::lock_guard<std::mutex> lk(m);
    if (u.kind == WorkUnit::Kind::kFilter) {
      ++filters;
      return filterToJsonLine(validFilter(p, u.zones, u.scenario, u.scenario != 1));
    }
    ++trials;
    TrialRecord t = validTrial(p, u.zones, u.scenario, u.planner, true);
    t.key.threads = u.threads;
    return trialToJsonLine(t);
  };
  o.reference_runs_only = true;
  StudyReport r = runStudy(p, o);
  EXPECT_EQ(filters, 3u);
  EXPECT_EQ(trials, 0u);
  EXPECT_EQ(r.filters_run, 3u);
  EXPECT_EQ(r.trials_total, 6u);
  EXPECT_EQ(r.trials_run, 2u);       // scenario 1's two trials: recorded infeasible, not run
  EXPECT_EQ(r.trials_deferred, 4u);
  EXPECT_EQ(r.trials_left, 0u);
  EXPECT_EQ(readStudyRecords(dir).filters.size(), 3u);
  // A second run of the same kind has nothing to do; a run without the flag runs the trials only.
  r = runStudy(p, o);
  EXPECT_EQ(r.filters_run, 0u);
  EXPECT_EQ(r.trials_deferred, 4u);
  o.reference_runs_only = false;
  r = runStudy(p, o);
  EXPECT_EQ(filters, 3u);
  EXPECT_EQ(r.filters_run, 0u);
  EXPECT_EQ(r.trials_run, 4u);
  EXPECT_EQ(r.trials_deferred, 0u);
  EXPECT_EQ(readStudyRecords(dir).trials.size(), 6u);
  std::system(("rm -rf '" + dir + "'").c_str());
}
