#include "ezlift/geometry/text_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <filesystem>
#include <system_error>
#include <vector>

#include "ezlift/geometry/input_error.h"
#include "ezlift/geometry/termination_cleanup.h"

namespace ezlift::geometry {
namespace {

std::string errnoText(int err) { return std::error_code(err, std::generic_category()).message(); }

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw InputError(path, "(file)", reason);
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  int close() {
    const int r = ::close(fd_);
    fd_ = -1;
    return r;
  }

 private:
  int fd_;
};

}  // namespace

std::string readTextFile(const std::string& path, std::size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO that has no writer would otherwise block forever. Reads are
  // blocking again afterwards; a FIFO without a writer then reads as empty (an error below).
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) fail(path, "cannot open for reading: " + errnoText(errno));
  Fd guard(fd);
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail(path, "cannot stat: " + errnoText(errno));
  if (S_ISDIR(st.st_mode)) fail(path, "is a directory, not a file");
  if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode) && !S_ISCHR(st.st_mode)) {
    fail(path, "is not a regular file, pipe or character device");
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) fail(path, "fcntl failed: " + errnoText(errno));
  std::string text;
  std::vector<char> buf(1 << 16);
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(path, "read failed: " + errnoText(errno));
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
      fail(path, "file is larger than " + std::to_string(max_bytes) + " bytes");
    }
    text.append(buf.data(), static_cast<std::size_t>(n));
  }
  if (text.empty()) fail(path, "file is empty");
  return text;
}

namespace {

/// Writes to an existing non-regular target (a character device such as /dev/null or
/// /dev/stdout, or a FIFO with a reader) in place: there is nothing to rename over.
void writeStream(const std::string& path, const std::string& text) {
  // O_NONBLOCK on open only: a FIFO without a reader fails (ENXIO) instead of blocking.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) fail(path, "cannot open for writing: " + errnoText(errno));
  Fd guard(fd);
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) fail(path, "fcntl failed: " + errnoText(errno));
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(path, "write failed: " + errnoText(errno));
    }
    written += static_cast<std::size_t>(n);
  }
  if (guard.close() != 0) fail(path, "close failed: " + errnoText(errno));
}

}  // namespace

OutputKind checkOutputFile(const std::string& path, const std::string& field) {
  namespace fs = std::filesystem;
  const auto bad = [&](const std::string& reason) { throw InputError(path, field, reason); };
  const fs::path target(path);
  if (path.empty() || !target.has_filename() || target.filename() == "." || target.filename() == "..") {
    bad("not a file name");
  }
  std::error_code ec;
  if (fs::is_directory(target, ec)) bad("is a directory");
  // Never rename over a device or a FIFO (as root that would replace /dev/null), nor over
  // anything in /dev or /proc (/dev/stdout is a symlink that may point at a regular file).
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  const bool special_dir = path.rfind("/dev/", 0) == 0 || path.rfind("/proc/", 0) == 0;
  if (exists && (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode) || special_dir)) {
    if (!S_ISREG(st.st_mode) && !S_ISCHR(st.st_mode) && !S_ISFIFO(st.st_mode)) bad("is not a file");
    return OutputKind::kInPlace;
  }
  if (exists && !S_ISREG(st.st_mode)) bad("is not a regular file");
  if (special_dir) bad("cannot create a file in " + target.parent_path().string() + ": not done in /dev or /proc");
  const fs::path dir = target.parent_path();
  const std::string dir_text = dir.empty() ? std::string(".") : dir.string();
  struct stat dst {};
  if (::stat(dir_text.c_str(), &dst) != 0) {
    bad("cannot create a file in " + dir_text + ": directory does not exist (" + errnoText(errno) + ")");
  }
  if (!S_ISDIR(dst.st_mode)) bad("cannot create a file in " + dir_text + ": it is not a directory");
  if (::access(dir_text.c_str(), W_OK | X_OK) != 0) {
    bad("cannot create a file in " + dir_text + ": directory is not writable (" + errnoText(errno) + ")");
  }
  return OutputKind::kReplace;
}

void writeFileInPlace(const std::string& path, const std::string& source_file) {
  const int in = ::open(source_file.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) fail(path, "cannot read " + source_file + ": " + errnoText(errno));
  Fd in_guard(in);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) fail(path, "cannot open for writing: " + errnoText(errno));
  Fd guard(fd);
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) fail(path, "fcntl failed: " + errnoText(errno));
  std::vector<char> buf(1 << 16);
  for (;;) {
    const ssize_t n = ::read(in, buf.data(), buf.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(path, "read failed: " + errnoText(errno));
    }
    if (n == 0) break;
    std::size_t written = 0;
    while (written < static_cast<std::size_t>(n)) {
      const ssize_t w = ::write(fd, buf.data() + written, static_cast<std::size_t>(n) - written);
      if (w < 0) {
        if (errno == EINTR) continue;
        fail(path, "write failed: " + errnoText(errno));
      }
      written += static_cast<std::size_t>(w);
    }
  }
  if (guard.close() != 0) fail(path, "close failed: " + errnoText(errno));
}

void writeTextFileAtomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  if (checkOutputFile(path) == OutputKind::kInPlace) {
    writeStream(path, text);
    return;
  }
  const fs::path target(path);
  const fs::path dir = target.parent_path();
  const std::string dir_text = dir.empty() ? std::string(".") : dir.string();

  static std::atomic<unsigned long> counter{0};
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    tmp = (dir / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                  std::to_string(counter.fetch_add(1))))
              .string();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) fail(path, "cannot create a file in " + dir_text + ": " + errnoText(errno));
  }
  if (fd < 0) fail(path, "cannot create a temporary file in " + dir_text);
  Fd guard(fd);
  const TerminationCleanupPath cleanup(tmp);  // removed if a termination signal arrives now
  const auto abandon = [&](const std::string& what, int err) {
    if (guard.get() >= 0) guard.close();
    ::unlink(tmp.c_str());
    fail(path, what + ": " + errnoText(err));
  };
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon("write failed", errno);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) abandon("fsync failed", errno);
  if (guard.close() != 0) abandon("close failed", errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) abandon("cannot replace the file", errno);
  const int dfd = ::open(dir_text.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace ezlift::geometry
