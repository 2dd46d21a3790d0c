#include "ezlift/io/text_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <system_error>
#include <vector>

#include "ezlift/io/input_error.h"
#include "posix_fd.h"

namespace ezlift::io {
namespace {

using detail::errnoText;
using detail::Fd;
using detail::failFile;

}  // namespace

std::string readTextFile(const std::string& path, std::size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO that has no writer would otherwise block forever. Reads are
  // blocking again afterwards; a FIFO without a writer then reads as empty (an error below).
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) failFile(path, "cannot open for reading: " + errnoText(errno));
  Fd guard(fd);
  struct stat st {};
  if (::fstat(fd, &st) != 0) failFile(path, "cannot stat: " + errnoText(errno));
  if (S_ISDIR(st.st_mode)) failFile(path, "is a directory, not a file");
  if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode) && !S_ISCHR(st.st_mode)) {
    failFile(path, "is not a regular file, pipe or character device");
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) failFile(path, "fcntl failed: " + errnoText(errno));
  std::string text;
  std::vector<char> buf(1 << 16);
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      failFile(path, "read failed: " + errnoText(errno));
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
      failFile(path, "file is larger than " + std::to_string(max_bytes) + " bytes");
    }
    text.append(buf.data(), static_cast<std::size_t>(n));
  }
  if (text.empty()) failFile(path, "file is empty");
  return text;
}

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
  if (in < 0) failFile(path, "cannot read " + source_file + ": " + errnoText(errno));
  Fd in_guard(in);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) failFile(path, "cannot open for writing: " + errnoText(errno));
  Fd guard(fd);
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) failFile(path, "fcntl failed: " + errnoText(errno));
  std::vector<char> buf(1 << 16);
  for (;;) {
    const ssize_t n = ::read(in, buf.data(), buf.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      failFile(path, "read failed: " + errnoText(errno));
    }
    if (n == 0) break;
    if (const int err = detail::writeAll(fd, buf.data(), static_cast<std::size_t>(n))) {
      failFile(path, "write failed: " + errnoText(err));
    }
  }
  if (guard.close() != 0) failFile(path, "close failed: " + errnoText(errno));
}

namespace detail {

int writeAll(int fd, const char* data, std::size_t size) {
  std::size_t written = 0;
  while (written < size) {
    const ssize_t n = ::write(fd, data + written, size - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    written += static_cast<std::size_t>(n);
  }
  return 0;
}

}  // namespace detail

}  // namespace ezlift::io
