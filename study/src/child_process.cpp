#include "ezlift/study/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <stdexcept>

#include "ezlift/geometry/termination_cleanup.h"

namespace ezlift::study {

namespace {

constexpr std::size_t kMaxErrBytes = 65536;  // the last 64 KiB of a child's stderr are kept

// Two pipes (stdout, stderr of the child), close-on-exec: [0] read end, [1] write end.
struct ChildPipes {
  int out[2] = {-1, -1};
  int err[2] = {-1, -1};
  ChildPipes() {
    if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    if (::pipe2(err, O_CLOEXEC) != 0) {
      const int e = errno;
      closeAll();
      throw std::runtime_error(std::string("pipe: ") + std::strerror(e));
    }
  }
  void closeAll() {
    for (int* fd : {&out[0], &out[1], &err[0], &err[1]}) {
      if (*fd >= 0) ::close(*fd);
      *fd = -1;
    }
  }
};

// Child side: writes `text` whole to fd (async-signal-safe calls only).
void writeAll(int fd, const char* data, std::size_t size) {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t w = ::write(fd, data + done, size - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;
    done += static_cast<std::size_t>(w);
  }
}

// The exit status or the signal of a wait status.
void setStatus(ChildResult& result, int status) {
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
}

// Child side: the exec of runChildProcess (returns only when it fails).
void execChild(char* const* args, bool search_path) {
  if (search_path) {
    ::execvp(args[0], args);
  } else {
    ::execv(args[0], args);
  }
}

// Parent side: reads the child's stdout and stderr to their ends, then reaps it. A failed poll
// or read leaves the output incomplete: the child is killed, reaped, and the error thrown.
ChildResult collect(pid_t pid, ChildPipes& pipes) {
  ::close(pipes.out[1]);
  ::close(pipes.err[1]);
  pipes.out[1] = pipes.err[1] = -1;
  ChildResult result;
  pollfd fds[2] = {{pipes.out[0], POLLIN, 0}, {pipes.err[0], POLLIN, 0}};
  int open_fds = 2;
  char buf[65536];
  std::string io_error;
  while (open_fds > 0 && io_error.empty()) {
    const int r = ::poll(fds, 2, -1);
    if (r < 0) {
      if (errno == EINTR) continue;
      io_error = std::string("poll: ") + std::strerror(errno);
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        std::string& target = i == 0 ? result.out : result.err;
        target.append(buf, static_cast<std::size_t>(n));
        if (i == 1 && target.size() > kMaxErrBytes) target.erase(0, target.size() - kMaxErrBytes);
      } else if (n == 0) {
        fds[i].fd = -1;
        --open_fds;
      } else if (errno != EINTR && errno != EAGAIN) {
        io_error = std::string("read from the child: ") + std::strerror(errno);
        break;
      }
    }
  }
  pipes.closeAll();
  if (!io_error.empty()) ::kill(pid, SIGKILL);  // never leave it running (or a zombie) behind
  const int status = geometry::waitChildProcess(pid);
  if (status < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  if (!io_error.empty()) throw std::runtime_error(io_error);
  setStatus(result, status);
  return result;
}

// runChildProcess without pipes: the child keeps this process's stdin, stdout and stderr.
ChildResult runWithOwnStdio(char* const* args, bool search_path) {
  const pid_t pid = geometry::forkChildProcess();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    execChild(args, search_path);
    ::_exit(127);
  }
  const int status = geometry::waitChildProcess(pid);
  if (status < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  ChildResult result;
  setStatus(result, status);
  return result;
}

}  // namespace

std::string ChildResult::describe() const {
  if (signal != 0) {
    const char* name = ::strsignal(signal);
    return "killed by signal " + std::to_string(signal) + " (" + (name ? name : "?") + ")";
  }
  return "exit status " + std::to_string(exit_code);
}

std::string currentExecutable() {
  std::string buf(4096, '\0');
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n < 0) throw std::runtime_error(std::string("cannot read /proc/self/exe: ") + std::strerror(errno));
  if (n == 0) throw std::runtime_error("cannot read /proc/self/exe: empty link");
  buf.resize(static_cast<std::size_t>(n));
  return buf;
}

ChildResult runChildProcess(const std::vector<std::string>& argv, const ChildProcessOptions& options) {
  if (argv.empty()) throw std::invalid_argument("runChildProcess: empty argv");
  // Everything the child needs is prepared before fork (only async-signal-safe calls after it).
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  if (!options.capture_output) return runWithOwnStdio(args.data(), options.search_path);
  ChildPipes pipes;
  const pid_t pid = geometry::forkChildProcess();
  if (pid < 0) {
    const int e = errno;
    pipes.closeAll();
    throw std::runtime_error(std::string("fork: ") + std::strerror(e));
  }
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, 0);
    ::dup2(pipes.out[1], 1);
    ::dup2(pipes.err[1], 2);
    execChild(args.data(), options.search_path);
    // Say why on the child's stderr (the parent reports its last line): async-signal-safe calls only.
    const int e = errno;
    char msg[64] = "exec failed: errno ";
    std::size_t len = std::strlen(msg);
    char digits[12];
    int d = 0;
    for (int v = e; d == 0 || v > 0; v /= 10) digits[d++] = static_cast<char>('0' + v % 10);
    while (d > 0 && len < sizeof msg - 2) msg[len++] = digits[--d];
    msg[len++] = '\n';
    writeAll(2, msg, len);
    ::_exit(127);
  }
  return collect(pid, pipes);
}

ChildResult runForkedJob(const std::function<std::string()>& job) {
  if (!job) throw std::invalid_argument("runForkedJob: no job");
  ChildPipes pipes;
  std::fflush(nullptr);  // nothing buffered in this process is written twice by the copy
  const pid_t pid = geometry::forkChildProcess();
  if (pid < 0) {
    const int e = errno;
    pipes.closeAll();
    throw std::runtime_error(std::string("fork: ") + std::strerror(e));
  }
  if (pid == 0) {
    ::close(pipes.out[0]);
    ::close(pipes.err[0]);
    int code = 0;
    std::string out, err;
    try {
      out = job();
    } catch (const std::exception& e) {
      err = e.what();
      code = 1;
    } catch (...) {
      err = "unknown exception";
      code = 1;
    }
    writeAll(pipes.out[1], out.data(), out.size());
    writeAll(pipes.err[1], err.data(), err.size());
    ::_exit(code);  // no atexit handlers or stdio flushes of this process's copy
  }
  return collect(pid, pipes);
}

}  // namespace ezlift::study
