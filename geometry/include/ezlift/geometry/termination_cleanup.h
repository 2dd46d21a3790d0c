#pragma once
/// \file termination_cleanup.h
/// What a termination signal must undo: a small registry of temporary files and directories
/// and of child processes (forkChildProcess), emptied by a signal handler. A command killed with SIGTERM, SIGINT or
/// SIGHUP (e.g. by `timeout`) then leaves no temporary file or directory behind and no child
/// running. (SIGKILL cannot be caught: children of forkChildProcess() die with their parent
/// through PR_SET_PDEATHSIG instead.) Programs are run through study/child_process.h.
///
/// Registration is thread-safe and async-signal-safe to read: a fixed table of
/// kMaxTerminationCleanupEntries slots, claimed atomically. When the table is full a
/// registration is dropped (the path is still removed normally, only not on a signal).

#include <sys/types.h>

#include <cstddef>
#include <string>

namespace ezlift::geometry {

/// Slots of the registry (paths and children together).
inline constexpr std::size_t kMaxTerminationCleanupEntries = 256;

/// Seconds the handler waits for a child after SIGTERM before it sends SIGKILL.
inline constexpr double kChildTerminationGraceSeconds = 3.0;

/// Installs (idempotent, thread-safe) handlers for SIGTERM, SIGINT and SIGHUP that send SIGTERM
/// to every registered child and wait for it (SIGKILL after kChildTerminationGraceSeconds),
/// remove every registered path (a directory with everything in it), then terminate the process
/// by re-raising the signal with its default action (so the exit status still says which
/// signal). Only async-signal-safe calls run in the handler.
void installTerminationCleanup();

/// Registers `path` (a file or a directory) for removal on a termination signal while this
/// object lives. The destructor only unregisters: removing the path normally stays the owner's
/// job.
class TerminationCleanupPath {
 public:
  /// Registers `path` (at most PATH_MAX − 1 bytes; a longer one is not registered).
  explicit TerminationCleanupPath(const std::string& path);
  /// Unregisters the path (does not remove it).
  ~TerminationCleanupPath();
  TerminationCleanupPath(const TerminationCleanupPath&) = delete;             ///< not copyable
  TerminationCleanupPath& operator=(const TerminationCleanupPath&) = delete;  ///< not copyable

 private:
  int slot_;
};

/// For the child side of a fork(): the signals get their default actions back and the
/// inherited registry is forgotten (the parent's paths and children are not the child's to
/// clean up). Async-signal-safe.
void resetTerminationCleanupInChild();

/// fork() for a child that dies with this process: the termination signals are blocked across
/// the fork (one arriving meanwhile is handled once the child is registered); the child restores
/// their defaults (resetTerminationCleanupInChild), sets PR_SET_PDEATHSIG(SIGKILL) and exits
/// with status 127 if its parent died before that (getppid()). In the parent the child is
/// registered, to be terminated on a termination signal, until waitChildProcess() reaps it.
/// Returns as fork(): the pid in the parent, 0 in the child, -1 with errno set on failure. Once a
/// termination signal is being handled it never returns (no child is started while the process
/// dies).
pid_t forkChildProcess();

/// waitpid() for a child of forkChildProcess() (retrying on EINTR), then unregisters it.
/// Returns the wait status; -1 with errno set on failure. Once a termination signal is being
/// handled it never returns: the handler stops (and may reap) the child, and the process then
/// dies of the signal, so a caller never reports the child's SIGTERM or an ECHILD as its own
/// failure on the way out.
int waitChildProcess(pid_t pid);

}  // namespace ezlift::geometry
