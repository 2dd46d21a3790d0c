#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "ezlift/geometry/dubins.h"

#include "ezlift/geometry/bez_range.h"
#include "ezlift/geometry/cardioid_range.h"
#include "ezlift/geometry/table_range.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/scenario_io.h"

using namespace ezlift::geometry;
using ezlift::InputError;
namespace fs = std::filesystem;

namespace {

const std::string kData = EZLIFT_TEST_DATA_DIR;

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

#define EXPECT_SAME_DOUBLE(a, b) EXPECT_EQ(bits(a), bits(b)) << (a) << " vs " << (b)

void expectSameScenario(const Scenario& a, const Scenario& b) {
  EXPECT_SAME_DOUBLE(a.domain.x_min, b.domain.x_min);
  EXPECT_SAME_DOUBLE(a.domain.x_max, b.domain.x_max);
  EXPECT_SAME_DOUBLE(a.domain.y_min, b.domain.y_min);
  EXPECT_SAME_DOUBLE(a.domain.y_max, b.domain.y_max);
  EXPECT_SAME_DOUBLE(a.vehicle.speed, b.vehicle.speed);
  EXPECT_SAME_DOUBLE(a.vehicle.turn_radius, b.vehicle.turn_radius);
  EXPECT_SAME_DOUBLE(a.start.x, b.start.x);
  EXPECT_SAME_DOUBLE(a.start.y, b.start.y);
  EXPECT_SAME_DOUBLE(a.start.psi, b.start.psi);
  EXPECT_SAME_DOUBLE(a.goal.position.x(), b.goal.position.x());
  EXPECT_SAME_DOUBLE(a.goal.position.y(), b.goal.position.y());
  ASSERT_EQ(a.goal.heading.has_value(), b.goal.heading.has_value());
  if (a.goal.heading) {
    EXPECT_SAME_DOUBLE(*a.goal.heading, *b.goal.heading);
  }
  ASSERT_EQ(a.zones.size(), b.zones.size());
  for (std::size_t i = 0; i < a.zones.size(); ++i) {
    SCOPED_TRACE("zone " + std::to_string(i));
    EXPECT_SAME_DOUBLE(a.zones[i].center().x(), b.zones[i].center().x());
    EXPECT_SAME_DOUBLE(a.zones[i].center().y(), b.zones[i].center().y());
    EXPECT_SAME_DOUBLE(a.zones[i].range().maxRange(), b.zones[i].range().maxRange());
    EXPECT_SAME_DOUBLE(a.zones[i].range().minRange(), b.zones[i].range().minRange());
    EXPECT_EQ(a.zones[i].range().name(), b.zones[i].range().name());
  }
}

/// Runs `f`, which must throw InputError with exactly `field`, a reason containing
/// `reason_part`, the file `file`, and a one-line what() "FILE: FIELD: REASON".
void expectInputError(const std::function<void()>& f, const std::string& file,
                      const std::string& field, const std::string& reason_part) {
  try {
    f();
    ADD_FAILURE() << "no InputError; expected field " << field;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.field(), field) << what;
    EXPECT_EQ(e.file(), file) << what;
    EXPECT_NE(e.reason().find(reason_part), std::string::npos)
        << "reason \"" << e.reason() << "\" lacks \"" << reason_part << "\"";
    EXPECT_EQ(what, e.file() + ": " + e.field() + ": " + e.reason());
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_EQ(what.find('\r'), std::string::npos) << what;
    EXPECT_FALSE(e.reason().empty());
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

void expectParseError(const std::string& text, const std::string& field,
                      const std::string& reason_part) {
  expectInputError([&] { parseScenario(text, "test.json"); }, "test.json", field, reason_part);
}

const char* const kValid = R"({
  "domain": {"x": [0, 1], "y": [0, 1]},
  "vehicle": {"speed": 1.0, "turn_radius": 0.1},
  "start": [0, 0, 0],
  "goal": [1, 1, 0],
  "zones": [{"center": [0.3, 0.4], "r_max": 0.15, "r_min": 0.0}]
})";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) text.replace(p, from.size(), to);
  return text;
}

/// A unique scratch directory, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    static int n = 0;
    path_ = fs::temp_directory_path() /
            ("ezlift_scenario_io_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::size_t entries() const {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(path_), fs::directory_iterator()));
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

}  // namespace

// ---- accepted input ----------------------------------------------------------------------

TEST(ScenarioIo, ParsesTheDocumentedExample) {
  const Scenario s = parseScenario(kValid, "test.json");
  EXPECT_EQ(s.domain.x_min, 0.0);
  EXPECT_EQ(s.domain.x_max, 1.0);
  EXPECT_EQ(s.domain.y_max, 1.0);
  EXPECT_EQ(s.vehicle.speed, 1.0);
  EXPECT_EQ(s.vehicle.turn_radius, 0.1);
  EXPECT_EQ(s.start.x, 0.0);
  EXPECT_EQ(s.start.psi, 0.0);
  EXPECT_EQ(s.goal.position.x(), 1.0);
  ASSERT_TRUE(s.goal.heading.has_value());
  EXPECT_EQ(*s.goal.heading, 0.0);
  ASSERT_EQ(s.zones.size(), 1u);
  EXPECT_EQ(s.zones[0].center().x(), 0.3);
  EXPECT_EQ(s.zones[0].center().y(), 0.4);
  EXPECT_EQ(s.zones[0].maxRange(), 0.15);
  EXPECT_EQ(s.zones[0].range().minRange(), 0.0);
  EXPECT_EQ(s.zones[0].range().name(), "cardioid");
}

TEST(ScenarioIo, FreeGoalHeadingOptionalKeysAnyKeyOrder) {
  const Scenario f = loadScenario(kData + "/example_free_goal_heading.json");
  EXPECT_FALSE(f.goal.heading.has_value());
  ASSERT_EQ(f.zones.size(), 3u);
  EXPECT_EQ(f.zones[0].range().minRange(), 0.05);
  EXPECT_EQ(f.zones[1].range().minRange(), 0.0);  // r_min defaults to 0

  const Scenario r = loadScenario(kData + "/example_rectangular_domain.json");
  EXPECT_EQ(r.domain.x_min, -2.0);
  EXPECT_EQ(r.domain.x_max, 3.0);
  EXPECT_EQ(r.domain.y_max, 1.5);
  EXPECT_EQ(r.vehicle.speed, 2.5);
  EXPECT_EQ(r.vehicle.turn_radius, 0.25);
  EXPECT_EQ(r.start.x, -2.0);  // on the boundary: inside the closed domain
  EXPECT_EQ(r.goal.position.x(), 3.0);
  ASSERT_EQ(r.zones.size(), 3u);
  EXPECT_EQ(r.zones[2].range().minRange(), 0.25);  // r_min = r_max: a circular zone
  EXPECT_EQ(r.zones[2].range().maxRange(), 0.25);

  const Scenario e = loadScenario(kData + "/example_no_zones.json");
  EXPECT_TRUE(e.zones.empty());
}

TEST(ScenarioIo, IntegersAndLargeFiniteNumbersAreNumbers) {
  const Scenario s =
      parseScenario(replaced(kValid, "\"r_max\": 0.15", "\"r_max\": 1e300"), "test.json");
  EXPECT_EQ(s.zones[0].maxRange(), 1e300);
  const Scenario u = parseScenario(
      replaced(kValid, "\"speed\": 1.0", "\"speed\": 18446744073709551615"), "test.json");
  EXPECT_EQ(u.vehicle.speed, 18446744073709551615.0);
}

TEST(ScenarioIo, StartAndGoalOnTheBoundaryAreInside) {
  EXPECT_NO_THROW(parseScenario(replaced(kValid, "\"start\": [0, 0, 0]", "\"start\": [1, 0, 0]"),
                                "test.json"));
  EXPECT_NO_THROW(parseScenario(replaced(kValid, "\"goal\": [1, 1, 0]", "\"goal\": [0, 1, 0]"),
                                "test.json"));
}

// ---- rejected input: the fixtures in tests/data/bad -------------------------------------

namespace {
struct BadCase {
  const char* field;
  const char* reason;
};
// One entry per file in tests/data/bad (checked below).
const std::map<std::string, BadCase>& badCases() {
  static const std::map<std::string, BadCase> cases = {
      {"syntax_error.json", {"(json)", "invalid JSON at line 3, column 13"}},
      {"truncated.json", {"(json)", "invalid JSON at line"}},
      {"trailing_data.json", {"(json)", "expected end of input"}},
      {"comment.json", {"(json)", "invalid JSON at line 1, column 1"}},
      {"nan_literal.json", {"(json)", "invalid JSON at line 7"}},
      {"infinity_literal.json", {"(json)", "invalid JSON at line 3"}},
      {"invalid_utf8.json", {"(json)", "ill-formed UTF-8"}},
      {"number_overflow.json", {"start[0]", "number out of range of a double at line 4"}},
      {"integer_overflow.json", {"zones[0].r_max", "number out of range of a double"}},
      {"empty.json", {"(file)", "file is empty"}},
      {"not_an_object.json", {"(root)", "expected an object, got an array"}},
      {"duplicate_key.json", {"vehicle.speed", "duplicate key"}},
      {"duplicate_key_zone.json", {"zones[1].center", "duplicate key"}},
      {"duplicate_key_top.json", {"goal", "duplicate key"}},
      {"unknown_key_top.json", {"obstacles", "unknown key"}},
      {"unknown_key_domain.json", {"domain.z", "unknown key (allowed: x, y)"}},
      {"unknown_key_vehicle.json", {"vehicle.max_bank", "unknown key"}},
      {"unknown_key_zone.json", {"zones[1].radius", "unknown key (allowed: center, r_max, r_min, model, range_sigma)"}},
      {"range_sigma_negative.json", {"zones[1].range_sigma", "must be a finite number >= 0"}},
      {"range_sigma_string.json", {"zones[1].range_sigma", "expected a number"}},
      {"range_sigma_huge.json", {"zones[1].range_sigma", "must be <= 1e6"}},
      {"missing_domain.json", {"domain", "missing required key"}},
      {"missing_domain_y.json", {"domain.y", "missing required key"}},
      {"missing_vehicle_speed.json", {"vehicle.speed", "missing required key"}},
      {"missing_start.json", {"start", "missing required key"}},
      {"missing_zones.json", {"zones", "missing required key"}},
      {"missing_zone_center.json", {"zones[0].center", "missing required key"}},
      {"missing_zone_r_max.json", {"zones[1].r_max", "missing required key"}},
      {"string_for_number.json", {"vehicle.speed", "expected a number, got a string"}},
      {"bool_for_number.json", {"zones[0].r_max", "expected a number, got a boolean"}},
      {"null_for_number.json", {"start[2]", "expected a number, got null"}},
      {"object_for_number.json", {"vehicle.turn_radius", "expected a number, got an object"}},
      {"start_wrong_length.json", {"start", "expected an array of 3 numbers, got 2 elements"}},
      {"goal_wrong_length.json", {"goal", "expected an array of 3 numbers, got 4 elements"}},
      {"center_wrong_length.json", {"zones[1].center", "expected an array of 2 numbers, got 1"}},
      {"domain_x_not_array.json", {"domain.x", "expected an array of 2 numbers, got a number"}},
      {"vehicle_not_object.json", {"vehicle", "expected an object, got an array"}},
      {"zones_not_array.json", {"zones", "expected an array of zones, got an object"}},
      {"zone_not_object.json", {"zones[1]", "expected an object, got an array"}},
      {"goal_heading_string.json", {"goal[2]", "expected a number, got a string"}},
      {"model_not_string.json", {"zones[2].model", "expected a string, got a number"}},
      {"unknown_model.json", {"zones[2].model", "unknown model \"circle\" (supported: cardioid, bez, table)"}},
      {"speed_zero.json", {"vehicle.speed", "must be > 0, got 0"}},
      {"speed_negative.json", {"vehicle.speed", "must be > 0, got -1.0"}},
      {"turn_radius_zero.json", {"vehicle.turn_radius", "must be > 0, got 0.0"}},
      {"turn_radius_negative.json", {"vehicle.turn_radius", "must be > 0, got -0.1"}},
      {"r_max_zero.json", {"zones[0].r_max", "degenerate"}},
      {"r_max_negative.json", {"zones[0].r_max", "must be > 0, got -0.15"}},
      {"r_min_negative.json", {"zones[0].r_min", "must be >= 0, got -0.01"}},
      {"r_min_above_r_max.json", {"zones[2].r_min", "must not exceed r_max, got r_min = 0.2 > r_max = 0.1"}},
      {"domain_x_reversed.json", {"domain.x", "lower bound must be less than upper bound, got [1.0, 0.0]"}},
      {"domain_y_zero_height.json", {"domain.y", "positive area"}},
      {"domain_width_overflow.json", {"domain.x", "overflows"}},
      {"start_outside_domain.json", {"start", "position (-0.001, 0.0) is outside the domain [0.0, 1.0] x [0.0, 1.0]"}},
      {"goal_outside_domain.json", {"goal", "position (1.5, 1.0) is outside the domain"}},
  };
  return cases;
}
}  // namespace

TEST(ScenarioIo, EveryBadFixtureIsRejectedWithItsField) {
  for (const auto& [name, expected] : badCases()) {
    SCOPED_TRACE(name);
    const std::string path = kData + "/bad/" + name;
    ASSERT_TRUE(fs::exists(path));
    expectInputError([&] { loadScenario(path); }, path, expected.field, expected.reason);
    if (name != "empty.json") {  // the same error through parseScenario
      expectInputError([&] { parseScenario(readText(path), "x.json"); }, "x.json",
                       expected.field, expected.reason);
    }
  }
}

TEST(ScenarioIo, EveryBadFixtureHasAnExpectation) {
  std::set<std::string> on_disk;
  for (const auto& entry : fs::directory_iterator(kData + "/bad")) {
    on_disk.insert(entry.path().filename().string());
  }
  std::set<std::string> listed;
  for (const auto& kv : badCases()) listed.insert(kv.first);
  EXPECT_EQ(on_disk, listed);
}

// ---- rejected input: cases not worth a fixture file ------------------------------------

TEST(ScenarioIo, InvalidJsonSaysWhere) {
  expectParseError("", "(json)", "invalid JSON at line 1, column 1");
  expectParseError("   \n", "(json)", "unexpected end of input");
  expectParseError("{\"domain\": {\"x\": [0, 1],\n  \"y\": [0, 1]}}, 5",
                   "(json)", "invalid JSON at line 2, column 16");
  expectParseError(std::string(kValid) + " {}", "(json)", "line 7, column 3");
  expectParseError("{\"a\": 1,}", "(json)", "line 1, column 9");
}

TEST(ScenarioIo, TooManyZones) {
  std::string zones;
  const std::string one = R"({"center": [0.5, 0.5], "r_max": 0.1})";
  zones.reserve((one.size() + 1) * (kMaxScenarioZones + 1));
  for (std::size_t i = 0; i < kMaxScenarioZones + 1; ++i) zones += (i ? "," : "") + one;
  const std::string text = replaced(
      kValid, R"([{"center": [0.3, 0.4], "r_max": 0.15, "r_min": 0.0}])", "[" + zones + "]");
  expectParseError(text, "zones", "too many zones: more than 100000 (limit 100000)");
  // Exactly at the limit is fine.
  const std::string at_limit = replaced(text, "[" + one + ",", "[");
  EXPECT_EQ(parseScenario(at_limit, "t").zones.size(), kMaxScenarioZones);
}

TEST(ScenarioIo, OnlyTheGoalHeadingMayBeNull) {
  expectParseError(replaced(kValid, "\"goal\": [1, 1, 0]", "\"goal\": [1, null, 0]"), "goal[1]",
                   "expected a number, got null");
  expectParseError(replaced(kValid, "\"speed\": 1.0", "\"speed\": null"), "vehicle.speed",
                   "got null");
  expectParseError(replaced(kValid, "\"goal\": [1, 1, 0]", "\"goal\": null"), "goal",
                   "expected an array of 3 numbers, got null");
  expectParseError(replaced(kValid, "\"r_min\": 0.0", "\"r_min\": null"), "zones[0].r_min",
                   "got null");
}

TEST(ScenarioIo, TurnRadiusMustKeepTheDubinsSolverFinite) {
  // A subnormal R passed "> 0" but made 1/R infinite: the Dubins solver then threw from inside
  // OMPL's planner (found by fuzzing `plan`).
  expectParseError(replaced(kValid, "\"turn_radius\": 0.1", "\"turn_radius\": 1e-310"), "vehicle.turn_radius",
                   "must be at least 2.2250738585072014e-308");
  // Normal but so small that the domain's diagonal / R overflows.
  const std::string wide = replaced(kValid, "\"x\": [0, 1]", "\"x\": [0, 1e300]");
  expectParseError(replaced(wide, "\"turn_radius\": 0.1", "\"turn_radius\": 1e-10"), "vehicle.turn_radius",
                   "is too small for the domain");
  // Normal, but so small that rounding of positions becomes heading errors (1e-300 and 1e-12
  // were accepted, and the planners' paths then failed verification at the goal heading).
  for (const char* tiny : {"1e-300", "1e-12", "1.4e-8"}) {
    expectParseError(replaced(kValid, "\"turn_radius\": 0.1", std::string("\"turn_radius\": ") + tiny),
                     "vehicle.turn_radius", "is too small for the start and goal: below 1e-08 times");
  }
  EXPECT_NO_THROW(parseScenario(replaced(kValid, "\"turn_radius\": 0.1", "\"turn_radius\": 1.5e-8"), "t"));
  EXPECT_DOUBLE_EQ(minTurnRadiusFor({0.0, 0.0, 0.0}, {1.0, 1.0}), 1e-8 * std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(minTurnRadiusFor({1e6, 0.0, 0.0}, {1e6 + 1.0, -5.0}), 1e-2 + 1e-8);
  // A huge R made a turn's length 2πR overflow (found by fuzzing the Dubins solver).
  expectParseError(replaced(kValid, "\"turn_radius\": 0.1", "\"turn_radius\": 1.7e308"), "vehicle.turn_radius",
                   "must be at most");
  // Allowed on its own, but a domain this wide would make Dubins path lengths overflow.
  expectParseError(replaced(replaced(kValid, "\"x\": [0, 1]", "\"x\": [0, 1.5e308]"), "\"turn_radius\": 0.1",
                            "\"turn_radius\": 1e307"),
                   "vehicle.turn_radius", "is too large for the domain");
  Scenario s = parseScenario(kValid, "t");
  s.vehicle.turn_radius = 4e-320;
  EXPECT_THROW(validateScenario(s, "t"), InputError);
}

TEST(ScenarioIo, MessagesStayOnOneLine) {
  // A key holding a newline (JSON escape) and a source name holding one.
  expectParseError(replaced(kValid, "\"start\"", "\"start\\nx\": 1, \"start\""), "[\"start\\u000ax\"]",
                   "unknown key");
  expectInputError([&] { parseScenario("{", "bad\nname.json"); }, "bad\\nname.json", "(json)",
                   "invalid JSON");
  expectParseError("{\n\n\"domain\": tru}", "(json)", "invalid JSON at line 3");
  // The parser quotes the offending token: invalid UTF-8 is escaped, long tokens are cut.
  try {
    loadScenario(kData + "/bad/invalid_utf8.json");
    ADD_FAILURE();
  } catch (const InputError& e) {
    for (const char c : std::string(e.what())) {
      EXPECT_TRUE(c >= 0x20 && c < 0x7f) << e.what();
    }
    EXPECT_NE(std::string(e.what()).find("\\xff"), std::string::npos) << e.what();
  }
  const std::string long_token = "{\"" + std::string(100000, 'k') + "\x01\": 1}";
  try {
    parseScenario(long_token, "t");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "(json)");
    EXPECT_LT(std::string(e.what()).size(), 400u) << e.what();
  }
}

TEST(ScenarioIo, DuplicateKeysNested) {
  expectParseError(replaced(kValid, "\"x\": [0, 1],", "\"x\": [0, 1], \"x\": [0, 1],"),
                   "domain.x", "duplicate key");
  expectParseError(replaced(kValid, "\"r_min\": 0.0", "\"r_min\": 0.0, \"r_min\": 0.0"),
                   "zones[0].r_min", "duplicate key");
  // Equal keys in different objects are not duplicates.
  EXPECT_NO_THROW(parseScenario(kValid, "t"));
}

TEST(ScenarioIo, UnusualKeysAreQuotedInTheField) {
  // Found by fuzzing: an empty key gave an empty field, and a key holding a newline (a JSON
  // escape) broke the one-line error. Such keys are quoted and escaped in brackets.
  expectParseError(replaced(kValid, "\"domain\":", "\"\": 1, \"\": 2, \"domain\":"), "[\"\"]", "duplicate key");
  expectParseError(replaced(kValid, "\"speed\":", "\"a\\nb\": 1, \"speed\":"), "vehicle[\"a\\u000ab\"]",
                   "unknown key");
  expectParseError(replaced(kValid, "\"speed\":", "\"a.b \\\"c\\\"\": 1, \"speed\":"),
                   "vehicle[\"a.b \\\"c\\\"\"]", "unknown key");
  // A newline anywhere in an InputError's parts is escaped.
  const InputError e("a\nfile", "f", "two\nlines");
  EXPECT_STREQ(e.what(), "a\\nfile: f: two\\nlines");
}

TEST(ScenarioIo, UnknownKeyInsideNestedUnknownStructure) {
  expectParseError(replaced(kValid, "\"zones\":", "\"extra\": {\"a\": [1, 2]}, \"zones\":"),
                   "extra", "unknown key");
}

TEST(ScenarioIo, PathologicalNestingIsCutShort) {
  const std::string deep = std::string(200, '[') + std::string(200, ']');
  try {
    parseScenario(replaced(kValid, "\"start\": [0, 0, 0]", "\"start\": " + deep), "t");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field().rfind("start[0][0]", 0), 0u) << e.what();
    EXPECT_NE(e.reason().find("nesting deeper than 64 levels"), std::string::npos);
  }
}

TEST(ScenarioIo, ZoneCentreOutsideTheDomainIsAllowed) {
  const Scenario s = parseScenario(replaced(kValid, "[0.3, 0.4]", "[1.1, -0.05]"), "t");
  EXPECT_EQ(s.zones[0].center().x(), 1.1);
}

// ---- validateScenario: the invariants on in-memory scenarios (non-finite values etc.) ----

TEST(ScenarioIo, ValidateScenarioRejectsNonFiniteAndInvalidValues) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Scenario good = parseScenario(kValid, "t");
  EXPECT_NO_THROW(validateScenario(good, "<mem>"));
  auto expectBad = [&](const std::function<void(Scenario&)>& mutate, const std::string& field,
                       const std::string& reason) {
    Scenario s = good;
    mutate(s);
    expectInputError([&] { validateScenario(s, "<mem>"); }, "<mem>", field, reason);
    expectInputError([&] { scenarioToJson(s); }, "<scenario>", field, reason);
  };
  expectBad([&](Scenario& s) { s.domain.x_max = inf; }, "domain.x", "finite");
  expectBad([&](Scenario& s) { s.domain.y_min = nan; }, "domain.y", "finite");
  expectBad([&](Scenario& s) { s.domain.x_max = 0.0; }, "domain.x", "positive area");
  expectBad([&](Scenario& s) { s.vehicle.speed = nan; }, "vehicle.speed", "finite");
  expectBad([&](Scenario& s) { s.vehicle.turn_radius = -inf; }, "vehicle.turn_radius", "finite");
  expectBad([&](Scenario& s) { s.start.psi = nan; }, "start[2]", "finite");
  expectBad([&](Scenario& s) { s.start.x = 2.0; }, "start", "outside the domain");
  expectBad([&](Scenario& s) { s.goal.position.y() = inf; }, "goal[1]", "finite");
  expectBad([&](Scenario& s) { s.goal.heading = inf; }, "goal[2]", "finite");
  expectBad([&](Scenario& s) { s.goal.position.x() = -1e-300; }, "goal", "outside the domain");
  expectBad([&](Scenario& s) { s.zones.push_back(EngagementZone::cardioid({0.5, 0.5}, 0.0)); },
            "zones[1].r_max", "degenerate");
}

TEST(ScenarioIo, OnlyKnownModelsCanBeWritten) {
  class Disc final : public RangeModel {
   public:
    double range(double) const override { return 0.1; }
    double rangeDerivative(double) const override { return 0.0; }
    double maxRange() const override { return 0.1; }
    double minRange() const override { return 0.1; }
    double slopeBound() const override { return 0.0; }
    double curvatureBound() const override { return 0.0; }
    std::string name() const override { return "disc"; }
  };
  Scenario s = parseScenario(kValid, "t");
  s.zones.emplace_back(Eigen::Vector2d(0.5, 0.5), std::make_shared<Disc>());
  EXPECT_NO_THROW(validateScenario(s, "t"));
  expectInputError([&] { scenarioToJson(s); }, "<scenario>", "zones[1].model",
                   "range model \"disc\" cannot be written");
}

// ---- writing and round trips -------------------------------------------------------------

TEST(ScenarioIo, RoundTripIsExact) {
  for (const char* name : {"default_scenario.json", "example_free_goal_heading.json",
                           "example_no_zones.json", "example_rectangular_domain.json",
                           "generated_seed1_n24.json"}) {
    SCOPED_TRACE(name);
    const Scenario a = loadScenario(kData + "/" + name);
    const std::string text = scenarioToJson(a);
    const Scenario b = parseScenario(text, "roundtrip");
    expectSameScenario(a, b);
    EXPECT_EQ(scenarioToJson(b), text);  // the output is a fixed point
  }
  // The canonical files are exactly what scenarioToJson writes.
  EXPECT_EQ(scenarioToJson(loadScenario(kData + "/default_scenario.json")),
            readText(kData + "/default_scenario.json"));
  EXPECT_EQ(scenarioToJson(loadScenario(kData + "/generated_seed1_n24.json")),
            readText(kData + "/generated_seed1_n24.json"));
}

TEST(ScenarioIo, RoundTripOfAwkwardDoublesIsBitExact) {
  std::mt19937_64 rng(12345);  // test input only; its exact values do not matter
  auto anyFinite = [&] {
    for (;;) {
      const std::uint64_t b = rng();
      double v;
      std::memcpy(&v, &b, sizeof v);
      if (std::isfinite(v)) return v;
    }
  };
  const double special[] = {0.1,     1.0 / 3.0, -0.0,     5e-324, 2.2250738585072014e-308,
                            1e-300,  0.15,      1 - 1e-16, 1e300,  1.7976931348623157e308,
                            3.141592653589793, -3.141592653589793, 123456789.0123456789};
  for (int trial = 0; trial < 2000; ++trial) {
    Scenario s;
    const double a = trial < 13 ? special[trial] : anyFinite();
    const double b = anyFinite();
    s.domain = Domain{-1.0, 1.0, -1.0, 1.0};
    s.start = LiftedState{std::fmod(a, 1.0), std::fmod(b, 1.0), a};
    s.goal.position = Eigen::Vector2d(std::fmod(b, 1.0), -0.0);
    s.goal.heading = (trial % 3 == 0) ? std::optional<double>() : std::optional<double>(b);
    s.vehicle.speed = std::abs(a) > 0 ? std::abs(a) : 1.0;
    // Any radius a scenario accepts, [minTurnRadiusFor(start, goal), DBL_MAX / 16], small enough that the
    // domain's diagonal plus 6πR stays below DBL_MAX / 2.
    s.vehicle.turn_radius = std::clamp(std::abs(b), minTurnRadiusFor(s.start, s.goal.position), kMaxDubinsTurnRadius / 8);
    const double rmax = std::abs(b) > 0 ? std::abs(b) : 0.5;
    s.zones.push_back(EngagementZone::cardioid({a, b}, rmax, rmax * 0.3));
    s.zones.push_back(EngagementZone::cardioid({-0.0, 5e-324}, rmax, 0.0));
    const Scenario back = parseScenario(scenarioToJson(s), "roundtrip");
    expectSameScenario(s, back);
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "trial " << trial << ": " << scenarioToJson(s);
      break;
    }
  }
}

TEST(ScenarioIo, WrittenFormatIsReadable) {
  const std::string text = scenarioToJson(parseScenario(kValid, "t"));
  EXPECT_EQ(text,
            "{\n"
            "  \"domain\": {\"x\": [0.0, 1.0], \"y\": [0.0, 1.0]},\n"
            "  \"vehicle\": {\"speed\": 1.0, \"turn_radius\": 0.1},\n"
            "  \"start\": [0.0, 0.0, 0.0],\n"
            "  \"goal\": [1.0, 1.0, 0.0],\n"
            "  \"zones\": [\n"
            "    {\"center\": [0.3, 0.4], \"r_max\": 0.15, \"r_min\": 0.0, \"model\": "
            "\"cardioid\"}\n"
            "  ]\n"
            "}\n");
  Scenario free = parseScenario(kValid, "t");
  free.goal.heading.reset();
  free.zones.clear();
  const std::string t2 = scenarioToJson(free);
  EXPECT_NE(t2.find("\"goal\": [1.0, 1.0, null]"), std::string::npos) << t2;
  EXPECT_NE(t2.find("\"zones\": []"), std::string::npos) << t2;
  EXPECT_FALSE(parseScenario(t2, "t").goal.heading.has_value());
}

// ---- files ---------------------------------------------------------------------------------

TEST(ScenarioIo, LoadFileErrors) {
  TempDir dir;
  const std::string missing = dir.file("missing.json");
  expectInputError([&] { loadScenario(missing); }, missing, "(file)",
                   "cannot open for reading: No such file or directory");
  expectInputError([&] { loadScenario(dir.path().string()); }, dir.path().string(), "(file)",
                   "is a directory");
  const std::string empty = dir.file("empty.json");
  std::ofstream(empty).close();
  expectInputError([&] { loadScenario(empty); }, empty, "(file)", "file is empty");
  expectInputError([&] { loadScenario(""); }, "", "(file)", "cannot open for reading");
  if (::geteuid() != 0) {
    const std::string locked = dir.file("locked.json");
    std::ofstream(locked) << kValid;
    fs::permissions(locked, fs::perms::none);
    expectInputError([&] { loadScenario(locked); }, locked, "(file)", "Permission denied");
  } else {
    // Root reads anything a permission bit forbids; a file whose read() fails is still there.
    expectInputError([&] { loadScenario("/proc/self/mem"); }, "/proc/self/mem", "(file)", "read failed");
  }
}

TEST(ScenarioIo, SaveWritesAtomicallyAndRoundTrips) {
  TempDir dir;
  const std::string path = dir.file("out.json");
  const Scenario s = defaultScenario();
  saveScenario(s, path);
  EXPECT_EQ(readText(path), scenarioToJson(s));
  expectSameScenario(loadScenario(path), s);
  EXPECT_EQ(dir.entries(), 1u);  // no temporary left behind

  // Overwrite an existing file.
  saveScenario(parseScenario(kValid, "t"), path);
  EXPECT_EQ(loadScenario(path).zones.size(), 1u);
  EXPECT_EQ(dir.entries(), 1u);

  // A relative path (the current directory).
  const fs::path old = fs::current_path();
  fs::current_path(dir.path());
  saveScenario(s, "relative.json");
  fs::current_path(old);
  EXPECT_EQ(readText(dir.file("relative.json")), scenarioToJson(s));
}

TEST(ScenarioIo, SaveErrorsLeaveNothingBehind) {
  TempDir dir;
  const std::string nowhere = dir.file("no/such/dir/out.json");
  expectInputError([&] { saveScenario(defaultScenario(), nowhere); }, nowhere, "(file)",
                   "No such file or directory");
  expectInputError([&] { saveScenario(defaultScenario(), dir.path().string()); },
                   dir.path().string(), "(file)", "is a directory");
  const std::string slash = dir.file("sub") + "/";
  expectInputError([&] { saveScenario(defaultScenario(), slash); }, slash, "(file)",
                   "not a file name");
  EXPECT_EQ(dir.entries(), 0u);

  // An invalid scenario is refused before anything is written; the old file survives.
  const std::string path = dir.file("keep.json");
  saveScenario(defaultScenario(), path);
  Scenario bad = defaultScenario();
  bad.vehicle.speed = 0.0;
  expectInputError([&] { saveScenario(bad, path); }, "<scenario>", "vehicle.speed", "> 0");
  EXPECT_EQ(readText(path), defaultScenarioJson());
  EXPECT_EQ(dir.entries(), 1u);

  if (::geteuid() != 0) {
    const fs::path ro = dir.path() / "ro";
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    const std::string target = (ro / "out.json").string();
    expectInputError([&] { saveScenario(defaultScenario(), target); }, target, "(file)",
                     "Permission denied");
    fs::permissions(ro, fs::perms::owner_all);
  } else {
    // Root writes past permission bits; nobody creates files in /proc.
    const std::string target = "/proc/ezlift_test_out.json";
    expectInputError([&] { saveScenario(defaultScenario(), target); }, target, "(file)", "cannot create");
  }
}

// ---- the default scenario -----------------------------------------------------------------

TEST(DefaultScenario, IsValidAndEqualsItsJson) {
  const Scenario s = defaultScenario();
  EXPECT_NO_THROW(validateScenario(s, "<default>"));
  EXPECT_EQ(s.zones.size(), 16u);
  EXPECT_EQ(s.start.x, 0.0);
  EXPECT_EQ(s.start.y, 0.0);
  EXPECT_EQ(s.start.psi, 0.0);
  EXPECT_EQ(s.goal.position, Eigen::Vector2d(1.0, 1.0));
  ASSERT_TRUE(s.goal.heading.has_value());
  EXPECT_EQ(*s.goal.heading, 0.0);
  EXPECT_EQ(s.vehicle.speed, 1.0);
  EXPECT_EQ(s.vehicle.turn_radius, 0.1);
  for (const auto& z : s.zones) {
    EXPECT_EQ(z.maxRange(), 0.15);
    EXPECT_EQ(z.range().minRange(), 0.0);
    EXPECT_FALSE(z.contains(s.start));
    EXPECT_FALSE(z.contains(s.goal.state()));
    // Paper-like: start and goal clear of every conservative disc by more than R.
    EXPECT_GT(z.distance(s.start) - z.maxRange(), s.vehicle.turn_radius);
    EXPECT_GT(z.distance(s.goal.state()) - z.maxRange(), s.vehicle.turn_radius);
  }
  expectSameScenario(parseScenario(defaultScenarioJson(), "<default>"), s);
  EXPECT_EQ(defaultScenarioJson(), scenarioToJson(s));
  EXPECT_EQ(readText(kData + "/default_scenario.json"), defaultScenarioJson());
}

TEST(ScenarioIo, RangeSigmaRoundTrips) {
  Scenario s = defaultScenario();
  s.zones[0] = EngagementZone(s.zones[0].center(), s.zones[0].rangePtr(), 0.125);
  const Scenario back = parseScenario(scenarioToJson(s), "<memory>");
  EXPECT_EQ(back.zones[0].rangeSigma(), 0.125);
  EXPECT_EQ(back.zones[1].rangeSigma(), 0.0);
  EXPECT_EQ(scenarioToJson(back), scenarioToJson(s));
}

// ---- zone models: bez and table (issue 16) ---------------------------------------------------

namespace {
const char* const kCardioidZone = R"({"center": [0.3, 0.4], "r_max": 0.15, "r_min": 0.0})";
std::string withZone(const std::string& zone) { return replaced(kValid, kCardioidZone, zone); }
}  // namespace

TEST(ScenarioIo, ReadsAndWritesEveryModel) {
  const std::string text = replaced(
      kValid, kCardioidZone,
      R"({"center": [0.3, 0.4], "r_max": 0.15},
         {"center": [0.6, 0.5], "model": "bez", "pursuer_range": 0.1, "speed_ratio": 0.5, "capture_radius": 0.02},
         {"center": [0.7, 0.2], "model": "bez", "pursuer_range": 0.1, "speed_ratio": 0.25},
         {"center": [0.8, 0.8], "model": "table", "ranges": [0, 0.05, 0.1, 0.15]})");
  const Scenario s = parseScenario(text, "t.json");
  ASSERT_EQ(s.zones.size(), 4u);
  EXPECT_EQ(s.zones[0].range().name(), "cardioid");
  const auto* bez = dynamic_cast<const BezRange*>(&s.zones[1].range());
  ASSERT_NE(bez, nullptr);
  EXPECT_EQ(bez->pursuerRange(), 0.1);
  EXPECT_EQ(bez->speedRatio(), 0.5);
  EXPECT_EQ(bez->captureRadius(), 0.02);
  EXPECT_NEAR(bez->maxRange(), 0.1 * 1.5 + 0.02, 1e-15);
  EXPECT_EQ(dynamic_cast<const BezRange&>(s.zones[2].range()).captureRadius(), 0.0);  // default
  const auto* table = dynamic_cast<const TableRange*>(&s.zones[3].range());
  ASSERT_NE(table, nullptr);
  EXPECT_EQ(table->ranges(), (std::vector<double>{0, 0.05, 0.1, 0.15}));
  // Written back with each model's own keys, and read back bit for bit.
  const std::string json = scenarioToJson(s);
  EXPECT_NE(json.find(R"("model": "bez", "pursuer_range": 0.1, "speed_ratio": 0.5, "capture_radius": 0.02})"),
            std::string::npos) << json;
  EXPECT_NE(json.find(R"("model": "table", "ranges": [0.0, 0.05, 0.1, 0.15]})"), std::string::npos) << json;
  const Scenario back = parseScenario(json, "back.json");
  expectSameScenario(s, back);
  for (std::size_t i = 0; i < s.zones.size(); ++i) {
    EXPECT_TRUE(sameRangeFunction(s.zones[i].range(), back.zones[i].range())) << i;
  }
  EXPECT_EQ(scenarioToJson(back), json);
}

TEST(ScenarioIo, RejectsBadBezZones) {
  const std::string bez = R"({"center": [0.6, 0.5], "model": "bez", "pursuer_range": 0.1, "speed_ratio": 0.5})";
  const auto bad = [&](const std::string& from, const std::string& to, const char* field, const char* reason) {
    SCOPED_TRACE(to);
    expectParseError(withZone(replaced(bez, from, to)), field, reason);
  };
  bad(R"("pursuer_range": 0.1)", R"("pursuer_range": 0)", "zones[0].pursuer_range", "must be > 0, got 0 (a zero-range zone is degenerate");
  bad(R"("pursuer_range": 0.1)", R"("pursuer_range": -0.1)", "zones[0].pursuer_range", "must be > 0, got -0.1");
  bad(R"("pursuer_range": 0.1)", R"("pursuer_range": "0.1")", "zones[0].pursuer_range", "expected a number, got a string");
  bad(R"("pursuer_range": 0.1)", R"("pursuer_range": 1.5e308)", "zones[0].pursuer_range", "overflows a double");
  bad(R"("pursuer_range": 0.1, )", "", "zones[0].pursuer_range", "missing required key");
  bad(R"("speed_ratio": 0.5)", R"("speed_ratio": 1)", "zones[0].speed_ratio", "must lie in (0, 1) (aircraft speed / pursuer speed), got 1");
  bad(R"("speed_ratio": 0.5)", R"("speed_ratio": 0)", "zones[0].speed_ratio", "must lie in (0, 1)");
  bad(R"("speed_ratio": 0.5)", R"("speed_ratio": 1.5)", "zones[0].speed_ratio", "got 1.5");
  bad(R"("speed_ratio": 0.5)", R"("speed_ratio": -0.5)", "zones[0].speed_ratio", "got -0.5");
  bad(R"("speed_ratio": 0.5)", R"("speed_ratio": null)", "zones[0].speed_ratio", "expected a number, got null");
  bad(R"(, "speed_ratio": 0.5)", "", "zones[0].speed_ratio", "missing required key");
  bad(R"("speed_ratio": 0.5)", R"("speed_ratio": 0.5, "capture_radius": -0.01)", "zones[0].capture_radius", "must be >= 0, got -0.01");
  bad(R"("speed_ratio": 0.5)", R"("speed_ratio": 0.5, "capture_radius": [0])", "zones[0].capture_radius", "expected a number, got an array");
  bad(R"("speed_ratio": 0.5)", R"("speed_ratio": 0.5, "r_max": 0.1)", "zones[0].r_max", "is a key of model \"cardioid\", not of this zone's model \"bez\"");
  bad(R"("speed_ratio": 0.5)", R"("speed_ratio": 0.5, "ranges": [1, 1])", "zones[0].ranges", "is a key of model \"table\"");
  bad(R"("speed_ratio": 0.5)", R"("speed_ratio": 0.5, "radius": 1)", "zones[0].radius",
      "unknown key (allowed: center, pursuer_range, speed_ratio, capture_radius, model, range_sigma)");
  bad(R"("model": "bez")", R"("model": "BEZ")", "zones[0].model", "unknown model \"BEZ\" (supported: cardioid, bez, table)");
  bad(R"("model": "bez")", R"("model": 1)", "zones[0].model", "expected a string, got a number");
  // A cardioid zone (model absent or explicit) must not carry the BEZ's keys either.
  expectParseError(withZone(R"({"center": [0.3, 0.4], "r_max": 0.15, "speed_ratio": 0.5})"), "zones[0].speed_ratio",
                   "is a key of model \"bez\", not of this zone's model \"cardioid\"");
}

TEST(ScenarioIo, RejectsBadTableZones) {
  const auto bad = [&](const std::string& ranges, const char* field, const char* reason) {
    SCOPED_TRACE(ranges);
    expectParseError(withZone(R"({"center": [0.6, 0.5], "model": "table", "ranges": )" + ranges + "}"), field, reason);
  };
  bad("[]", "zones[0].ranges", "expected an array of 2 to 10001 numbers, got 0 elements");
  bad("[0.1]", "zones[0].ranges", "got 1 element");
  bad("0.1", "zones[0].ranges", "expected an array of 2 to 10001 numbers, got a number");
  bad("{}", "zones[0].ranges", "got an object");
  bad("[0, 0, 0]", "zones[0].ranges", "all samples are 0 (a zero-range zone is degenerate; omit the zone)");
  bad("[0.1, -0.1]", "zones[0].ranges[1]", "must be >= 0, got -0.1");
  bad("[0.1, null]", "zones[0].ranges[1]", "expected a number, got null");
  bad("[0.1, \"1\"]", "zones[0].ranges[1]", "expected a number, got a string");
  bad("[0.1, 1e400]", "zones[0].ranges[1]", "number out of range of a double");
  std::string steep = "[0, 1e307";
  for (int k = 0; k < 1000; ++k) steep += ", 1";
  bad(steep + "]", "zones[0].ranges[1]", "the slope from the previous sample overflows a double");
  std::string many = "[";
  for (std::size_t k = 0; k <= kMaxTableRangeSamples; ++k) many += k ? ",0.1" : "0.1";
  bad(many + "]", "zones[0].ranges", "got 10002 elements");
  expectParseError(withZone(R"({"center": [0.6, 0.5], "model": "table"})"), "zones[0].ranges", "missing required key");
  expectParseError(withZone(R"({"center": [0.6, 0.5], "model": "table", "ranges": [1, 1], "r_min": 0})"),
                   "zones[0].r_min", "is a key of model \"cardioid\", not of this zone's model \"table\"");
  expectParseError(withZone(R"({"model": "table", "ranges": [1, 1]})"), "zones[0].center", "missing required key");
  // At the limit is fine.
  std::string limit = "[";
  for (std::size_t k = 0; k < kMaxTableRangeSamples; ++k) limit += k ? ",0.1" : "0.1";
  EXPECT_NO_THROW(parseScenario(withZone(R"({"center": [0.6, 0.5], "model": "table", "ranges": )" + limit + "]}"), "t"));
}
