#pragma once
/// \file child_process.h
/// Running a program as a child process and collecting its output (POSIX fork/exec).
///
/// The Monte Carlo study runs every planner run in a process of its own: OMPL seeds its random
/// generators once per process (see PlanOptions::seed), so only a fresh process reproduces a
/// run from its seed, and threads sharing one process would draw their generators' seeds in a
/// timing-dependent order.

#include <string>
#include <vector>

/// Internal infrastructure of the Monte Carlo tool and the command line (namespace `detail`):
/// installed because the `ezlift` tool uses it, not part of the stable API.
namespace ezlift::study {

/// How a child process ended and what it wrote.
struct ChildResult {
  int exit_code = -1;  ///< the exit status when the child exited normally, else -1
  int signal = 0;      ///< the signal that ended the child, else 0
  std::string out;     ///< everything it wrote on stdout
  std::string err;     ///< everything it wrote on stderr (at most the last 64 KiB)
  /// True iff the child exited normally with status 0.
  bool ok() const { return exit_code == 0 && signal == 0; }
  /// "exit status N" or "killed by signal N (NAME)".
  std::string describe() const;
};

/// Runs argv[0] (a path) with the arguments argv[1..], stdin from /dev/null, and waits for it.
/// The child is killed (SIGKILL) if this process dies first. Thread-safe: several threads may
/// run children at once. Throws std::runtime_error when the process cannot be started.
ChildResult runChildProcess(const std::vector<std::string>& argv);

/// The absolute path of the running executable (/proc/self/exe).
std::string currentExecutable();

}  // namespace ezlift::study
