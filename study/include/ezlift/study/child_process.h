#pragma once
/// \file child_process.h
/// The one way ezlift runs a planning job or another program in a child process, and collects
/// what it wrote (the study's jobs; also the figures' Python tools, which keep ezlift's stdio).
///
/// A job answers with one JSON line on its stdout (monte_carlo_trial.h, plan_comparison.h); its
/// exit status and stderr say why when it failed. Both ways of starting the child fork through
/// geometry::forkChildProcess: the child dies with this process (PR_SET_PDEATHSIG, also after
/// SIGKILL) and is terminated on SIGTERM/SIGINT/SIGHUP under geometry::installTerminationCleanup;
/// stdout and stderr are collected through pipes (unless ChildProcessOptions::capture_output is
/// false) and the child is reaped before returning. POSIX (Linux). Why a process per job:
/// docs/design_notes.md, "child_process.h".

#include <functional>
#include <string>
#include <vector>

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

/// How runChildProcess starts the program and what the child's standard streams are.
struct ChildProcessOptions {
  /// False: argv[0] is a path (execv). True: an argv[0] without '/' is looked up on PATH (execvp).
  bool search_path = false;
  /// True: stdin from /dev/null, stdout and stderr collected into the ChildResult. False: the
  /// child shares this process's stdin, stdout and stderr (its output reaches them as it is
  /// written; the ChildResult's out and err stay empty).
  bool capture_output = true;
};

/// Runs argv[0] with the arguments argv[1..] in a new process (fork + exec) and waits for it.
/// Thread-safe: several threads may run children at once (the Monte Carlo study's workers exec
/// the `ezlift` binary this way). Throws std::invalid_argument for an empty argv and
/// std::runtime_error when the process cannot be started, waited for, or its output cannot be
/// read. A program that cannot be executed gives exit status 127, with the reason on its
/// captured stderr when capture_output (nothing written otherwise).
ChildResult runChildProcess(const std::vector<std::string>& argv, const ChildProcessOptions& options = {});

/// Runs `job` in a forked copy of this process (no exec: the copy inherits every object, e.g. a
/// mesh world built once by the caller) and waits for it. What `job` returns becomes the child's
/// stdout, with exit status 0; an exception escaping it puts its what() on the child's stderr,
/// with exit status 1. Nothing the child does (OMPL's seeding included) reaches this process. The
/// child's own stderr stays this process's (only the exception message is captured).
/// Precondition: no other thread of this process holds a lock the job needs (after fork only the
/// calling thread exists); call from a single-threaded process, or exec (runChildProcess).
/// Throws std::runtime_error when the child cannot be started or its output cannot be read.
ChildResult runForkedJob(const std::function<std::string()>& job);

/// The absolute path of the running executable (/proc/self/exe). Throws std::runtime_error.
std::string currentExecutable();

}  // namespace ezlift::study
