// The termination-signal registry: a process killed by SIGTERM/SIGINT/SIGHUP removes its
// registered temporary files and folders, stops its registered children, and still dies of the
// signal. Each case runs in a forked process (the handlers are process-wide).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "ezlift/geometry/termination_cleanup.h"

namespace fs = std::filesystem;
using namespace ezlift::geometry;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ezlift-test-cleanup-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(TerminationCleanup, SignalRemovesRegisteredPathsAndDiesOfIt) {
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    const fs::path root = freshDir("paths");
    const fs::path dir = root / "tmpdir";
    const fs::path file = root / "tmpfile";
    const fs::path kept = root / "kept";
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      installTerminationCleanup();
      fs::create_directories(dir / "sub");
      std::ofstream(dir / "a") << "x";
      std::ofstream(dir / "sub" / "b") << "y";
      std::ofstream(file) << "z";
      std::ofstream(kept) << "k";
      const TerminationCleanupPath d(dir.string());
      const TerminationCleanupPath f(file.string());
      { const TerminationCleanupPath gone(kept.string()); }  // unregistered again: kept
      ::raise(sig);
      ::_exit(0);  // not reached
    }
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "status " << status;
    EXPECT_FALSE(fs::exists(dir)) << sig;
    EXPECT_FALSE(fs::exists(file)) << sig;
    EXPECT_TRUE(fs::exists(kept)) << sig;
    fs::remove_all(root);
  }
}

TEST(TerminationCleanup, SignalStopsChildrenAndKillNineTakesThemAlong) {
  const fs::path root = freshDir("children");
  const fs::path pidfile = root / "child.pid";
  for (int sig : {SIGTERM, SIGKILL}) {
    fs::remove(pidfile);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      installTerminationCleanup();
      const pid_t child = forkChildProcess();
      if (child == 0) {
        ::execlp("sleep", "sleep", "60", static_cast<char*>(nullptr));
        ::_exit(127);
      }
      if (child < 0) ::_exit(3);
      std::ofstream(pidfile) << child;
      ::pause();
      ::_exit(0);
    }
    pid_t child = 0;
    for (int i = 0; i < 500 && child == 0; ++i) {
      std::ifstream in(pidfile);
      if (!(in >> child)) {
        child = 0;
        ::usleep(10000);
      }
    }
    ASSERT_GT(child, 0);
    ::usleep(50000);
    ::kill(pid, sig);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig);
    // The grandchild is gone: reaped by the handler (SIGTERM) or killed by PR_SET_PDEATHSIG
    // (SIGKILL; reparented to init, which reaps it).
    bool gone = false;
    for (int i = 0; i < 500 && !gone; ++i) {
      gone = ::kill(child, 0) != 0;
      if (!gone) {
        // A zombie still answers kill(0): look at its state.
        std::ifstream stat("/proc/" + std::to_string(child) + "/stat");
        std::string a, b, state;
        gone = !(stat >> a >> b >> state) || state == "Z";
      }
      if (!gone) ::usleep(10000);
    }
    EXPECT_TRUE(gone) << "child " << child << " survived signal " << sig;
    if (!gone) ::kill(child, SIGKILL);
  }
  fs::remove_all(root);
}

TEST(TerminationCleanup, AWaiterOnAnotherThreadDoesNotReturnWhileTheProcessDies) {
  // The Monte Carlo study's workers wait for their children on their own threads while the
  // handler, on the main thread, stops and reaps the same children: a worker that got its
  // child's SIGTERM status or ECHILD back used to report it ("waitpid: No child processes") on
  // the way out. Here the marker file is written iff waitChildProcess returns.
  const fs::path root = freshDir("waiter");
  const fs::path pidfile = root / "child.pid";
  const fs::path returned = root / "returned";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    installTerminationCleanup();
    std::thread waiter([&] {
      const pid_t child = forkChildProcess();
      if (child == 0) {
        ::execlp("sleep", "sleep", "60", static_cast<char*>(nullptr));
        ::_exit(127);
      }
      std::ofstream(pidfile) << child;
      const int status = waitChildProcess(child);
      std::ofstream(returned) << status << " " << errno;
    });
    for (int i = 0; i < 500 && !fs::exists(pidfile); ++i) ::usleep(10000);
    ::usleep(50000);
    ::raise(SIGTERM);  // to this (the main) thread: the handler runs here
    waiter.join();     // not reached
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
  EXPECT_TRUE(fs::exists(pidfile));
  std::ifstream in(returned);
  std::string what((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_FALSE(fs::exists(returned)) << "waitChildProcess returned during termination: status/errno " << what;
  fs::remove_all(root);
}
