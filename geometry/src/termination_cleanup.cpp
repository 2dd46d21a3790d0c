#include "ezlift/geometry/termination_cleanup.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>
#include <mutex>

namespace ezlift::geometry {
namespace {

enum SlotState : int { kFree = 0, kFilling = 1, kPath = 2, kChild = 3 };

struct Slot {
  std::atomic<int> state{kFree};
  pid_t pid = 0;
  char path[PATH_MAX] = {};
};

Slot g_slots[kMaxTerminationCleanupEntries];
// Set by the handler before it touches a child: from then on the process is dying of a signal.
std::atomic<bool> g_terminating{false};
static_assert(std::atomic<bool>::is_always_lock_free, "read and written in a signal handler");

constexpr int kSignals[] = {SIGTERM, SIGINT, SIGHUP};

int claim() {
  for (std::size_t i = 0; i < kMaxTerminationCleanupEntries; ++i) {
    int expected = kFree;
    if (g_slots[i].state.compare_exchange_strong(expected, kFilling)) return static_cast<int>(i);
  }
  return -1;
}

void release(int slot) {
  if (slot >= 0) g_slots[slot].state.store(kFree);
}

// ---- inside the signal handler: async-signal-safe calls only ----------------------------------

/// Removes everything inside the directory `dfd` (recursively, `depth` levels at most).
void removeContents(int dfd, int depth) {
  alignas(8) char buf[4096];
  for (;;) {
    const long n = ::syscall(SYS_getdents64, dfd, buf, sizeof buf);
    if (n <= 0) return;
    bool removed_any = false;
    for (long off = 0; off < n;) {
      // glibc's dirent64 has the kernel's linux_dirent64 layout (the name runs to d_reclen).
      const auto* e = reinterpret_cast<const struct dirent64*>(buf + off);
      off += e->d_reclen;
      const char* name = e->d_name;
      if (std::strcmp(name, ".") == 0 || std::strcmp(name, "..") == 0) continue;
      if (::unlinkat(dfd, name, 0) == 0) {
        removed_any = true;
        continue;
      }
      if ((errno == EISDIR || errno == EPERM) && depth > 0) {
        const int sub = ::openat(dfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (sub >= 0) {
          removeContents(sub, depth - 1);
          ::close(sub);
        }
        if (::unlinkat(dfd, name, AT_REMOVEDIR) == 0) removed_any = true;
      }
    }
    if (removed_any) ::lseek(dfd, 0, SEEK_SET);  // entries moved: read the directory again
  }
}

void removePath(const char* path) {
  if (::unlink(path) == 0 || (errno != EISDIR && errno != EPERM)) return;
  const int dfd = ::open(path, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (dfd >= 0) {
    removeContents(dfd, 8);
    ::close(dfd);
  }
  ::rmdir(path);
}

double monotonicSeconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void terminateChildren() {
  bool any = false;
  for (auto& s : g_slots) {
    if (s.state.load() == kChild && s.pid > 0) {
      ::kill(s.pid, SIGTERM);
      any = true;
    }
  }
  if (!any) return;
  const double deadline = monotonicSeconds() + kChildTerminationGraceSeconds;
  for (;;) {
    bool running = false;
    for (auto& s : g_slots) {
      if (s.state.load() != kChild || s.pid <= 0) continue;
      const pid_t r = ::waitpid(s.pid, nullptr, WNOHANG);
      if (r == 0) running = true;
      else s.pid = 0;  // reaped (or not ours any more)
    }
    if (!running) return;
    if (monotonicSeconds() > deadline) break;
    const timespec pause{0, 10 * 1000 * 1000};
    ::nanosleep(&pause, nullptr);
  }
  for (auto& s : g_slots) {
    if (s.state.load() == kChild && s.pid > 0) {
      ::kill(s.pid, SIGKILL);
      ::waitpid(s.pid, nullptr, 0);
      s.pid = 0;
    }
  }
}

void onTerminationSignal(int sig) {
  const int saved_errno = errno;
  g_terminating.store(true);
  terminateChildren();
  for (auto& s : g_slots) {
    if (s.state.load() == kPath) removePath(s.path);
  }
  // Die of the same signal (the default action), so the exit status tells which one.
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, sig);
  ::sigprocmask(SIG_UNBLOCK, &set, nullptr);
  ::raise(sig);
  errno = saved_errno;
}

sigset_t terminationSignalSet() {
  sigset_t set;
  sigemptyset(&set);
  for (int sig : kSignals) sigaddset(&set, sig);
  return set;
}

}  // namespace

void installTerminationCleanup() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction sa {};
    sa.sa_handler = &onTerminationSignal;
    sa.sa_mask = terminationSignalSet();  // one cleanup at a time
    sa.sa_flags = 0;
    for (int sig : kSignals) {
      struct sigaction old {};
      // A signal ignored on entry (nohup, a shell's background job) stays ignored.
      if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

TerminationCleanupPath::TerminationCleanupPath(const std::string& path) : slot_(claim()) {
  if (slot_ < 0) return;
  if (path.size() >= PATH_MAX) {
    release(slot_);
    slot_ = -1;
    return;
  }
  std::memcpy(g_slots[slot_].path, path.c_str(), path.size() + 1);
  g_slots[slot_].state.store(kPath);
}

TerminationCleanupPath::~TerminationCleanupPath() { release(slot_); }

void resetTerminationCleanupInChild() {
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  for (int sig : kSignals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == &onTerminationSignal) ::sigaction(sig, &dfl, nullptr);
  }
  for (auto& s : g_slots) s.state.store(kFree);
}

pid_t forkChildProcess() {
  // The process is dying of a signal: a child started now could miss the handler's SIGTERM.
  while (g_terminating.load()) ::pause();
  const sigset_t block = terminationSignalSet();
  sigset_t old;
  ::pthread_sigmask(SIG_BLOCK, &block, &old);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    resetTerminationCleanupInChild();
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
    ::pthread_sigmask(SIG_SETMASK, &old, nullptr);
    return 0;
  }
  const int fork_errno = errno;
  if (pid > 0) {
    const int slot = claim();
    if (slot >= 0) {
      g_slots[slot].pid = pid;
      g_slots[slot].state.store(kChild);
    }
  }
  ::pthread_sigmask(SIG_SETMASK, &old, nullptr);
  errno = fork_errno;
  return pid;
}

int waitChildProcess(pid_t pid) {
  int status = 0;
  pid_t r;
  while ((r = ::waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
  }
  const int wait_errno = errno;
  // The handler (on another thread) has stopped the child, or reaped it first (ECHILD here), and
  // is about to end the process: what this caller would make of the status is not to be said.
  while (g_terminating.load()) ::pause();
  for (auto& s : g_slots) {
    if (s.state.load() == kChild && s.pid == pid) {
      s.state.store(kFree);
      break;
    }
  }
  if (r < 0) {
    errno = wait_errno;
    return -1;
  }
  return status;
}

}  // namespace ezlift::geometry
