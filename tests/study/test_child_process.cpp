// The study's one way to run a job in a child process (ezlift/study/child_process.h): exec'd
// programs and forked jobs, their output, exit status, signals and exceptions.
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "ezlift/study/child_process.h"

using namespace ezlift::study;

TEST(ChildProcess, ExecCollectsStdoutStderrAndTheExitStatus) {
  const ChildResult r = runChildProcess({"/bin/sh", "-c", "echo out; echo err >&2; exit 3"});
  EXPECT_EQ(r.out, "out\n");
  EXPECT_EQ(r.err, "err\n");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.signal, 0);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.describe(), "exit status 3");
  const ChildResult missing = runChildProcess({"/nonexistent/program"});
  EXPECT_EQ(missing.exit_code, 127);
  EXPECT_NE(missing.err.find("exec failed"), std::string::npos) << missing.err;
  EXPECT_THROW(runChildProcess({}), std::invalid_argument);
}

TEST(ChildProcess, ForkedJobReturnsItsLineAndKeepsItsStateToItself) {
  int counter = 0;
  const ChildResult r = runForkedJob([&] {
    ++counter;  // the child's copy
    return std::string("{\"pid\": ") + std::to_string(::getpid()) + "}\n";
  });
  EXPECT_TRUE(r.ok()) << r.describe();
  EXPECT_EQ(counter, 0);
  EXPECT_EQ(r.out.rfind("{\"pid\": ", 0), 0u) << r.out;
  EXPECT_EQ(r.out.find(std::to_string(::getpid()) + "}"), std::string::npos);  // another process
  EXPECT_TRUE(r.err.empty());
}

TEST(ChildProcess, ForkedJobExceptionAndSignal) {
  const ChildResult thrown = runForkedJob([]() -> std::string { throw std::runtime_error("no such luck"); });
  EXPECT_EQ(thrown.exit_code, 1);
  EXPECT_EQ(thrown.err, "no such luck");
  EXPECT_TRUE(thrown.out.empty());
  const ChildResult killed = runForkedJob([]() -> std::string {
    ::signal(SIGABRT, SIG_DFL);
    std::abort();
  });
  EXPECT_EQ(killed.signal, SIGABRT);
  EXPECT_EQ(killed.exit_code, -1);
  EXPECT_EQ(killed.describe().rfind("killed by signal 6", 0), 0u) << killed.describe();
}
