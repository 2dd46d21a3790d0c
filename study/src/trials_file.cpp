#include "ezlift/study/trials_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>
#include <mutex>
#include <vector>

#include <nlohmann/json.hpp>

#include "ezlift/io/input_error.h"

namespace ezlift::study {

namespace {

std::mutex& appendMutex() {
  static std::mutex m;
  return m;
}

bool validJson(const std::string& line) { return nlohmann::json::accept(line); }

std::string errnoText(int e) { return std::strerror(e); }

std::string parentDirectory(const std::string& path) {
  const auto slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// Reads the whole file; false when it does not exist. Every other failure names its errno.
bool readWholeFile(const std::string& path, std::string& text) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    const int e = errno;
    if (e == ENOENT) return false;
    throw InputError(path, "(file)", "cannot open for reading: " + errnoText(e));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    throw InputError(path, "(file)", "cannot stat: " + errnoText(e));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(path, "(file)", "is not a regular file");
  }
  if (static_cast<std::uint64_t>(st.st_size) > kMaxTrialsFileBytes) {
    ::close(fd);
    throw InputError(path, "(file)", "is " + std::to_string(st.st_size) + " bytes, more than the " +
                                         std::to_string(kMaxTrialsFileBytes >> 20) + " MiB a study file may hold");
  }
  std::vector<char> buf(1 << 16);
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0) {
      const int e = errno;
      if (e == EINTR) continue;
      ::close(fd);
      throw InputError(path, "(file)", "read failed: " + errnoText(e));
    }
    if (n == 0) break;
    text.append(buf.data(), static_cast<std::size_t>(n));
    if (text.size() > kMaxTrialsFileBytes) {  // grown since the fstat
      ::close(fd);
      throw InputError(path, "(file)", "grew past the " + std::to_string(kMaxTrialsFileBytes >> 20) + " MiB a study file may hold");
    }
  }
  ::close(fd);
  return true;
}

}  // namespace

TrialsFileContents parseTrialsText(const std::string& text, const std::string& path) {
  TrialsFileContents out;
  std::size_t pos = 0;
  std::size_t line_number = 0;
  while (pos < text.size()) {
    ++line_number;
    const std::size_t nl = text.find('\n', pos);
    const bool complete = nl != std::string::npos;
    const std::string line = text.substr(pos, complete ? nl - pos : std::string::npos);
    const bool last = !complete || nl + 1 == text.size();
    if (!complete || !validJson(line)) {
      if (last) {
        out.dropped_partial_last_line = true;
        break;
      }
      throw InputError(path, "line " + std::to_string(line_number),
                       "not a complete JSON record and not the last line (the file was damaged or edited)");
    }
    out.lines.push_back(line);
    pos = nl + 1;
    out.valid_bytes = pos;
  }
  return out;
}

TrialsFileContents readTrialsFile(const std::string& path) {
  std::string text;
  if (!readWholeFile(path, text)) return {};
  return parseTrialsText(text, path);
}

void syncDirectoryOf(const std::string& path) {
  const std::string dir = parentDirectory(path);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) throw InputError(dir, "(directory)", "cannot open to sync it: " + errnoText(errno));
  if (::fsync(dfd) != 0) {
    const int e = errno;
    ::close(dfd);
    // Some file systems cannot sync a directory (EINVAL); the entry is then as durable as they allow.
    if (e == EINVAL) return;
    throw InputError(dir, "(directory)", "fsync failed: " + errnoText(e));
  }
  ::close(dfd);
}

TrialsFileAppender::TrialsFileAppender(const std::string& path) : path_(path) {
  existing_ = readTrialsFile(path);
  struct stat before {};
  const bool existed = ::stat(path.c_str(), &before) == 0;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0) {
    const int e = errno;
    throw InputError(path, "(file)", "cannot open for appending: " +
                                         (e == ELOOP ? std::string("it is a symbolic link") : errnoText(e)));
  }
  const auto fail = [&](const std::string& what) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw InputError(path, "(file)", what + ": " + errnoText(e));
  };
  size_ = existing_.valid_bytes;
  struct stat st {};
  if (::fstat(fd_, &st) != 0) fail("cannot stat");
  if (static_cast<std::size_t>(st.st_size) != existing_.valid_bytes) {
    if (::ftruncate(fd_, static_cast<off_t>(existing_.valid_bytes)) != 0) fail("cannot cut off the partial last line");
    if (::fdatasync(fd_) != 0) fail("fdatasync failed");
  }
  if (!existed) {
    // A new file's records are durable only once its directory entry is.
    try {
      syncDirectoryOf(path);
    } catch (...) {
      ::close(fd_);
      fd_ = -1;
      throw;
    }
  }
}

TrialsFileAppender::~TrialsFileAppender() {
  if (fd_ >= 0) ::close(fd_);
}

void TrialsFileAppender::append(const std::string& line) {
  if (line.find('\n') != std::string::npos) throw std::invalid_argument("TrialsFileAppender: a record holds a newline");
  const std::string data = line + "\n";
  std::lock_guard<std::mutex> lock(appendMutex());
  if (failed_) throw InputError(path_, "(file)", "an earlier append failed: no more records are written by this run");
  // A failed write (a full disk) may leave part of the line: cut it off, so that records other
  // workers append later cannot turn it into a corrupt line in the middle of the file; and
  // refuse further appends, which could not be trusted either.
  const auto fail = [&](const std::string& what, int e) {
    failed_ = true;
    const bool cut = ::ftruncate(fd_, static_cast<off_t>(size_)) == 0;
    throw InputError(path_, "(file)", what + ": " + errnoText(e) + (cut ? "" : " (and the partial line could not be cut off)"));
  };
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd_, data.data() + done, data.size() - done);
    if (n < 0) {
      const int e = errno;
      if (e == EINTR) continue;
      fail("write failed", e);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fdatasync(fd_) != 0) fail("fdatasync failed", errno);
  size_ += data.size();
}

DirectoryLock::DirectoryLock(const std::string& dir) {
  const std::string path = dir + "/lock";
  // Never through a symbolic link, never anything but a regular file: the holder's pid is
  // written into it (a link to another file had that file truncated; a FIFO was accepted).
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
  if (fd_ < 0) {
    const int e = errno;
    throw InputError(dir, "(lock)", "cannot create the lock file " + path + ": " +
                                        (e == ELOOP ? std::string("it is a symbolic link") : errnoText(e)));
  }
  struct stat st {};
  const bool stat_ok = ::fstat(fd_, &st) == 0;
  const int stat_errno = errno;
  if (!stat_ok || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(dir, "(lock)", stat_ok ? path + " is not a regular file" : "cannot stat " + path + ": " + errnoText(stat_errno));
  }
  while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    if (e == EINTR) continue;
    std::string holder;
    if (e == EWOULDBLOCK) {
      char buf[32] = {0};
      const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
      if (n > 0) {
        holder.assign(buf, static_cast<std::size_t>(n));
        if (holder.find_first_not_of("0123456789") != std::string::npos) holder.clear();
      }
    }
    ::close(fd_);
    fd_ = -1;
    if (e != EWOULDBLOCK) throw InputError(dir, "(lock)", "cannot lock " + path + ": " + errnoText(e));
    throw InputError(dir, "(lock)",
                     "another ezlift montecarlo process" + (holder.empty() ? std::string() : " (pid " + holder + ")") +
                         " is using this directory: wait for it to end, then rerun the command to resume");
  }
  // Who holds it, for the message of a refused second run (informational only: the flock is the lock).
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) == 0) {
    const ssize_t n = ::pwrite(fd_, pid.data(), pid.size(), 0);
    (void)n;
  }
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace ezlift::study
