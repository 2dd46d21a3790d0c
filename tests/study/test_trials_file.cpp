// The crash-safe trials file and the directory lock (study/trials_file.h). Part of the
// test_monte_carlo program (tests/CMakeLists.txt).
#include <sys/resource.h>
#include <sys/stat.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "ezlift/io/input_error.h"
#include "ezlift/study/trials_file.h"
#include "study/monte_carlo_test_support.h"

using namespace ezlift;
using namespace ezlift::planner;
using namespace ezlift::study;
using namespace ezlift::study_test;

TEST(TrialsFile, PartialLastLineIsDroppedAndCutOff) {
  const std::string dir = tempDir("file");
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  const std::string path = dir + "/t.jsonl";
  {
    TrialsFileAppender f(path);
    EXPECT_TRUE(f.existing().lines.empty());
    f.append("{\"a\":1}");
    f.append("{\"a\":2}");
  }
  // A run killed in the middle of a write leaves a partial line.
  std::ofstream(path, std::ios::app) << "{\"a\":3, \"b\": [1, 2";
  {
    const TrialsFileContents c = readTrialsFile(path);
    EXPECT_EQ(c.lines.size(), 2u);
    EXPECT_TRUE(c.dropped_partial_last_line);
    TrialsFileAppender f(path);
    EXPECT_EQ(f.existing().lines.size(), 2u);
    f.append("{\"a\":3}");
  }
  EXPECT_EQ(readFile(path), "{\"a\":1}\n{\"a\":2}\n{\"a\":3}\n");
  // A complete but corrupt last line (e.g. garbage after a crash of the file system) is redone too.
  std::ofstream(path, std::ios::app) << "{\"a\":4}}\n";
  EXPECT_EQ(readTrialsFile(path).lines.size(), 3u);
  EXPECT_TRUE(readTrialsFile(path).dropped_partial_last_line);
  // Damage elsewhere is an error, not silently skipped.
  writeFile(path, "{\"a\":1}\ngarbage\n{\"a\":3}\n");
  EXPECT_THROW(readTrialsFile(path), InputError);
  EXPECT_THROW(TrialsFileAppender{path}, InputError);
  // A second process cannot hold the directory lock (flock locks per open file).
  {
    DirectoryLock lock(dir);
    EXPECT_THROW(DirectoryLock{dir}, InputError);
  }
  EXPECT_NO_THROW(DirectoryLock{dir});
  std::system(("rm -rf '" + dir + "'").c_str());
}

// A write that fails half-way (a full disk; here the file size limit) must not leave a torn line
// that later appends would bury in the middle of the file (which no resume could get past).
TEST(TrialsFile, AFailedAppendLeavesNoTornLineBehind) {
  const std::string dir = tempDir("full");
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  const std::string path = dir + "/t.jsonl";
  const std::string record = "{\"a\":\"" + std::string(50, 'x') + "\"}";  // 58 bytes + newline
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto previous = std::signal(SIGXFSZ, SIG_IGN);  // EFBIG instead of the signal
  {
    TrialsFileAppender f(path);
    struct rlimit small = old;
    small.rlim_cur = 100;  // room for one record and part of a second
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    f.append(record);
    EXPECT_THROW(f.append(record), InputError);
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &old), 0);
    EXPECT_THROW(f.append(record), InputError);  // refused after a failure
  }
  std::signal(SIGXFSZ, previous);
  EXPECT_EQ(readFile(path), record + "\n");
  std::system(("rm -rf '" + dir + "'").c_str());
}
