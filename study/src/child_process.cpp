#include "ezlift/study/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace ezlift::study {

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

ChildResult runChildProcess(const std::vector<std::string>& argv) {
  if (argv.empty()) throw std::invalid_argument("runChildProcess: empty argv");
  // Everything the child needs is prepared before fork (only async-signal-safe calls after it).
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) ::close(fd);
    throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, 0);
    ::dup2(out_pipe[1], 1);
    ::dup2(err_pipe[1], 2);
    ::execv(args[0], args.data());
    // Say why on the child's stderr (the parent reports its last line): async-signal-safe calls only.
    const int e = errno;
    char msg[64] = "exec failed: errno ";
    std::size_t len = std::strlen(msg);
    char digits[12];
    int d = 0;
    for (int v = e; d == 0 || v > 0; v /= 10) digits[d++] = static_cast<char>('0' + v % 10);
    while (d > 0 && len < sizeof msg - 2) msg[len++] = digits[--d];
    msg[len++] = '\n';
    const ssize_t w = ::write(2, msg, len);
    (void)w;
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  ChildResult result;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  int open_fds = 2;
  char buf[65536];
  std::string io_error;  // a failed poll or read: the output is incomplete, so the run is an error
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
        if (i == 1 && target.size() > 65536) target.erase(0, target.size() - 65536);
      } else if (n == 0) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      } else if (errno != EINTR && errno != EAGAIN) {
        io_error = std::string("read from the child: ") + std::strerror(errno);
        break;
      }
    }
  }
  for (const auto& f : fds) {
    if (f.fd >= 0) ::close(f.fd);
  }
  if (!io_error.empty()) ::kill(pid, SIGKILL);  // never leave it running (or a zombie) behind
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
  if (!io_error.empty()) throw std::runtime_error(io_error);
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

}  // namespace ezlift::study
