// Fuzz target: the records of a Monte Carlo study directory as `ezlift montecarlo summary` and a
// resume read them (trials_file.h's line splitting, the record parsers, monte_carlo_records.h's
// checks against the protocol) and then the summary itself (statistics, table, CSV, OMPL logs).
//
// Input: up to three parts separated by form feeds ('\f'):
//   PROTOCOL_JSON \f FILTER_JSONL \f TRIALS_JSONL   protocol.json's text, then the two files
//   FILTER_JSONL \f TRIALS_JSONL                     with a fixed protocol (below)
//   TRIALS_JSONL                                     fixed protocol, every scenario decided feasible
// Properties: either an InputError with a one-line message naming one of the three sources, or
// checked records that re-check after a round trip through their JSON lines and a summary whose
// counts are consistent (no more trials than expected, solved <= feasible, finite lengths >= 0).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <tuple>

#include "ezlift/io/input_error.h"
#include "ezlift/study/monte_carlo_records.h"
#include "ezlift/study/monte_carlo_study.h"
#include "ezlift/study/monte_carlo_summary.h"
#include "ezlift/study/trials_file.h"
#include "fuzz_check.h"
#include "study/study_records.h"

using namespace ezlift;
using namespace ezlift::planner;
using namespace ezlift::study;

namespace {

const MonteCarloProtocol& fixedProtocol() {
  static const MonteCarloProtocol p = [] {
    MonteCarloProtocol q;
    q.zones = {4, 8};
    q.scenarios = 3;
    q.unit = BudgetUnit::kIterations;
    q.budgets = parseBudgets("100,300", q.unit);
    q.filter_budget = parseBudgets("150", q.unit).front();
    q.planners = {"rrtstar", "rrtstar+discrete"};
    q.checkers = {"analytic"};
    return q;
  }();
  return p;
}

// Every scenario of the fixed protocol decided feasible (the one-part input's filter.jsonl).
std::string feasibleFilters() {
  std::string out;
  for (const auto& s : studyScenarios(fixedProtocol())) {
    out += filterToJsonLine(study_test::filterRecord(fixedProtocol(), s.zones, s.index, true, 1.5)) + "\n";
  }
  return out;
}

bool startsWithSource(const std::string& what) {
  for (const char* s : {"<protocol>: ", "<filters>", "<trials>"}) {
    if (what.rfind(s, 0) == 0) return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string default_filters = feasibleFilters();
  static const bool trace = std::getenv("EZLIFT_FUZZ_TRACE") != nullptr;  // what each input gave, on stderr
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t a = text.find('\f');
  const std::size_t b = a == std::string::npos ? std::string::npos : text.find('\f', a + 1);
  std::string protocol_text, filters_text, trials_text;
  bool fixed = true;
  if (b != std::string::npos) {
    fixed = false;
    protocol_text = text.substr(0, a);
    filters_text = text.substr(a + 1, b - a - 1);
    trials_text = text.substr(b + 1);
  } else if (a != std::string::npos) {
    filters_text = text.substr(0, a);
    trials_text = text.substr(a + 1);
  } else {
    filters_text = default_filters;
    trials_text = text;
  }
  MonteCarloProtocol protocol = fixedProtocol();
  Shard shard;
  StudyRecords records;
  try {
    if (!fixed) std::tie(protocol, shard) = parseStudyDirectoryJson(protocol_text, "<protocol>");
    records = parseStudyRecords(protocol, shard, parseTrialsText(filters_text, "<filters>").lines, "<filters>",
                                parseTrialsText(trials_text, "<trials>").lines, "<trials>");
  } catch (const InputError& e) {
    const std::string what = e.what();
    FUZZ_CHECK(what.find('\n') == std::string::npos, "multi-line error: %s", what.c_str());
    FUZZ_CHECK(startsWithSource(what), "error does not name its source: %s", what.c_str());
    if (trace) std::fprintf(stderr, "refused: %s\n", what.c_str());
    return 0;
  }
  // What was accepted re-checks after a round trip through its JSON line.
  for (const auto& t : records.trials) {
    const TrialRecord again = trialFromJsonLine(trialToJsonLine(t), "<round trip>");
    checkTrialRecord(protocol, shard, again, "<round trip>");
    FUZZ_CHECK(trialToJsonLine(again) == trialToJsonLine(t), "trial round trip changed: %s", trialToJsonLine(t).c_str());
  }
  for (const auto& f : records.filters) checkFilterRecord(protocol, shard, filterFromJsonLine(filterToJsonLine(f), "<round trip>"), "<round trip>");

  const StudySummary s = summarizeStudy(protocol, records.trials, records.filters, shard);
  FUZZ_CHECK(s.trials_present == records.trials.size(), "%zu trials present of %zu", s.trials_present, records.trials.size());
  FUZZ_CHECK(s.trials_present <= s.trials_expected, "%zu of %zu trials present", s.trials_present, s.trials_expected);
  for (const auto& r : s.rows) {
    FUZZ_CHECK(r.solved <= r.feasible, "solved %zu of %zu feasible", r.solved, r.feasible);
    FUZZ_CHECK(r.failed <= r.feasible, "failed %zu of %zu feasible", r.failed, r.feasible);
    if (r.success_rate) FUZZ_CHECK(*r.success_rate >= 0.0 && *r.success_rate <= 1.0, "success rate %g", *r.success_rate);
    if (r.mean_length) FUZZ_CHECK(std::isfinite(*r.mean_length) && *r.mean_length >= 0.0, "mean length %g", *r.mean_length);
    if (r.ci95_half_width) FUZZ_CHECK(std::isfinite(*r.ci95_half_width) && *r.ci95_half_width >= 0.0, "ci %g", *r.ci95_half_width);
  }
  for (const auto& z : s.per_zone_count) FUZZ_CHECK(z.infeasible <= z.scenarios_decided, "infeasible > decided");
  const std::string table = summaryTable(s);
  const std::string csv = summaryCsv(s);
  FUZZ_CHECK(!table.empty() && !csv.empty(), "empty summary");
  // One log per (N, budget), each holding the protocol: a valid protocol of hundreds of zone
  // counts and budgets (a few KB of input) asks for 10^5 logs of work proportional to that, not
  // a defect; the harness keeps to realistic sizes.
  if (protocol.zones.size() * protocol.budgets.size() <= 256) (void)omplBenchmarkLogs(s, records.trials, "fuzz");
  if (trace) std::fprintf(stderr, "summary: %zu filters, %zu of %zu trials\n", records.filters.size(), s.trials_present, s.trials_expected);
  return 0;
}
