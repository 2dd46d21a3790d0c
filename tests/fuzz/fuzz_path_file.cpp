// Fuzz target: the path file reader (planner/path_io.h) and the verifier behind `ezlift verify`.
// Properties: parsePathRecord either throws InputError with a one-line message naming the
// source, or returns a record whose JSON reads back to the same JSON; verifyPath on any parsed
// record against the default scenario returns a report (valid or with problems) and throws
// nothing; verifyPathRecord (every stated field cross-checked) likewise, never more valid than
// verifyPath, with at most max_problems listed and problem_count counting them all.
#include <cstdint>
#include <string>

#include "ezlift/geometry/default_scenario.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/path_verifier.h"
#include "ezlift/planner/path_io.h"
#include "ezlift/planner/path_record_check.h"
#include "fuzz_check.h"

using namespace ezlift;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const geometry::Scenario scenario = geometry::defaultScenario();
  const std::string text(reinterpret_cast<const char*>(data), size);
  planner::PathRecord record;
  try {
    record = planner::parsePathRecord(text, "<fuzz>");
  } catch (const InputError& e) {
    const std::string what = e.what();
    FUZZ_CHECK(what.find('\n') == std::string::npos, "multi-line error: %s", what.c_str());
    FUZZ_CHECK(what.rfind("<fuzz>: ", 0) == 0, "error does not name the source: %s", what.c_str());
    return 0;
  }
  const std::string json = planner::pathRecordToJson(record);
  const planner::PathRecord again = planner::parsePathRecord(json, "<round trip>");
  FUZZ_CHECK(planner::pathRecordToJson(again) == json, "round trip changed the record:\n%s", json.c_str());

  const geometry::VerificationReport report = geometry::verifyPath(record.path, scenario);
  FUZZ_CHECK(report.valid == report.problems.empty(), "valid=%d with %zu problems", report.valid ? 1 : 0,
             report.problems.size());
  for (const auto& p : report.problems) {
    FUZZ_CHECK(p.find('\n') == std::string::npos, "multi-line problem: %s", p.c_str());
  }

  const geometry::VerificationReport whole = planner::verifyPathRecord(record, scenario);
  FUZZ_CHECK(whole.valid == whole.problems.empty(), "record: valid=%d with %zu problems", whole.valid ? 1 : 0,
             whole.problems.size());
  FUZZ_CHECK(!whole.valid || report.valid, "the record is valid but its control path is not");
  FUZZ_CHECK(whole.problems.size() <= geometry::VerificationOptions{}.max_problems, "%zu problems listed",
             whole.problems.size());
  FUZZ_CHECK(whole.problem_count >= whole.problems.size(), "count %zu below the %zu listed", whole.problem_count,
             whole.problems.size());
  for (const auto& p : whole.problems) {
    FUZZ_CHECK(p.find('\n') == std::string::npos, "multi-line record problem: %s", p.c_str());
  }
  return 0;
}
