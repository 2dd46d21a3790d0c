// The one strict JSON reader (ezlift/io/strict_json.h): every failure is an InputError naming the
// file, the JSON path of the field and the reason.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "ezlift/io/input_error.h"
#include "ezlift/io/strict_json.h"

using namespace ezlift::io;
namespace fs = std::filesystem;

namespace {

/// what() of the InputError parsing `text` throws ("" when it parses).
std::string errorOf(const std::string& text, const StrictJsonLimits& limits = {}) {
  try {
    (void)parseStrictJson(text, "f.json", limits);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "f.json");
    return e.what();
  }
  return "";
}

}  // namespace

TEST(StrictJson, ParsesValidJson) {
  const nlohmann::json j = parseStrictJson(R"({"a": [1, 2.5, "x"], "b": {"c": null}})", "f.json");
  EXPECT_EQ(j.at("a").size(), 3u);
  EXPECT_EQ(j.at("a")[1].get<double>(), 2.5);
  EXPECT_TRUE(j.at("b").at("c").is_null());
}

TEST(StrictJson, EveryStrictnessRuleIsAnErrorNamingTheField) {
  EXPECT_EQ(errorOf(R"({"zones": [{"r": 1, "r": 2}]})"), "f.json: zones[0].r: duplicate key");
  EXPECT_EQ(errorOf(R"({"a": [0, 1e400]})"), "f.json: a[1]: number out of range of a double at line 1, column 15");
  EXPECT_EQ(errorOf(R"({"a": 1} x)").rfind("f.json: (json): invalid JSON at line 1, column 10: ", 0), 0u)
      << errorOf(R"({"a": 1} x)");
  EXPECT_EQ(errorOf("[[[1]]]", {2, 10}), "f.json: [0][0]: nesting deeper than 2 levels");
  EXPECT_EQ(errorOf(R"({"zones": [1, 2, 3]})", {64, 2}), "f.json: zones: too many zones: more than 2 (limit 2)");
  EXPECT_EQ(errorOf("{\"a\\nb\": 1, \"a\\nb\": 2}"), "f.json: [\"a\\u000ab\"]: duplicate key");
}

TEST(StrictJson, FieldPaths) {
  EXPECT_EQ(childKey("zones[0]", "r_max"), "zones[0].r_max");
  EXPECT_EQ(childKey("", "goal"), "goal");
  EXPECT_EQ(childKey("", ""), "[\"\"]");
  EXPECT_EQ(childKey("vehicle", "a b"), "vehicle[\"a b\"]");
  EXPECT_EQ(childIndex("zones", 3), "zones[3]");
  EXPECT_EQ(displayPath(""), "(root)");
}

TEST(StrictJson, ReadsFilesNamingThem) {
  const fs::path dir = fs::temp_directory_path() / ("ezlift_strict_json_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string good = (dir / "good.json").string(), bad = (dir / "bad.json").string();
  std::ofstream(good) << R"({"k": true})";
  std::ofstream(bad) << R"({"k": true, "k": false})";
  EXPECT_TRUE(readStrictJsonFile(good).at("k").get<bool>());
  try {
    (void)readStrictJsonFile(bad);
    ADD_FAILURE() << "a duplicate key was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), bad + ": k: duplicate key");
  }
  try {
    (void)readStrictJsonFile((dir / "missing.json").string());
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "(file)");
  }
  fs::remove_all(dir);
}

TEST(InputError, IsOneLineFileFieldReason) {
  const InputError e("a\nb.json", "x\ty", "bad\x01");
  EXPECT_EQ(std::string(e.what()), "a\\nb.json: x\\ty: bad\\x01");
  EXPECT_EQ(e.file(), "a\\nb.json");
  EXPECT_EQ(e.reason(), "bad\\x01");
}
