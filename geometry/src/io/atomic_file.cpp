#include "ezlift/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <vector>

#include "ezlift/geometry/termination_cleanup.h"
#include "ezlift/io/input_error.h"
#include "ezlift/io/text_file.h"
#include "posix_fd.h"

namespace ezlift::io {
namespace {

namespace fs = std::filesystem;
using detail::errnoText;
using detail::Fd;
using detail::failFile;

/// The directory a file `path` is created in ("." for a bare name).
std::string directoryOf(const std::string& path) {
  const fs::path dir = fs::path(path).parent_path();
  return dir.empty() ? std::string(".") : dir.string();
}

/// fsync of a directory, so that a rename in it survives a crash (best effort: some file
/// systems refuse to open or sync a directory).
void syncDirectory(const std::string& dir) {
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

/// Writes to an existing non-regular target (a character device such as /dev/null or
/// /dev/stdout, or a FIFO with a reader) in place: there is nothing to rename over.
void writeStream(const std::string& path, const std::string& text) {
  // O_NONBLOCK on open only: a FIFO without a reader fails (ENXIO) instead of blocking.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) failFile(path, "cannot open for writing: " + errnoText(errno));
  Fd guard(fd);
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) failFile(path, "fcntl failed: " + errnoText(errno));
  if (const int err = detail::writeAll(fd, text.data(), text.size())) failFile(path, "write failed: " + errnoText(err));
  if (guard.close() != 0) failFile(path, "close failed: " + errnoText(errno));
}

/// fsync of a regular file by name. Returns 0 or the errno.
int syncFile(const std::string& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno;
  Fd guard(fd);
  if (::fsync(fd) != 0) return errno;
  return 0;
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& text) {
  if (checkOutputFile(path) == OutputKind::kInPlace) {
    writeStream(path, text);
    return;
  }
  const fs::path target(path);
  const fs::path dir = target.parent_path();
  const std::string dir_text = directoryOf(path);

  static std::atomic<unsigned long> counter{0};
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    tmp = (dir / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                  std::to_string(counter.fetch_add(1))))
              .string();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) failFile(path, "cannot create a file in " + dir_text + ": " + errnoText(errno));
  }
  if (fd < 0) failFile(path, "cannot create a temporary file in " + dir_text);
  Fd guard(fd);
  const geometry::TerminationCleanupPath cleanup(tmp);  // removed if a termination signal arrives now
  const auto abandon = [&](const std::string& what, int err) {
    if (guard.get() >= 0) guard.close();
    ::unlink(tmp.c_str());
    failFile(path, what + ": " + errnoText(err));
  };
  if (const int err = detail::writeAll(fd, text.data(), text.size())) abandon("write failed", err);
  if (::fsync(fd) != 0) abandon("fsync failed", errno);
  if (guard.close() != 0) abandon("close failed", errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) abandon("cannot replace the file", errno);
  syncDirectory(dir_text);
}

AtomicFileSet::AtomicFileSet(const std::string& path, const std::string& field) : path_(path), field_(field) {
  in_place_ = checkOutputFile(path, field) == OutputKind::kInPlace;
  const fs::path target(path);
  std::error_code ec;
  // In place (a device or FIFO): staged in a private directory, then copied into the target.
  const fs::path dir = in_place_ ? fs::temp_directory_path(ec) : fs::path(directoryOf(path));
  const std::string templ = (dir / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  if (::mkdtemp(buf.data()) == nullptr) {
    const int err = errno;
    throw InputError(path, field, "cannot write in directory '" + dir.string() + "': " + errnoText(err));
  }
  dir_ = buf.data();
  cleanup_ = std::make_unique<geometry::TerminationCleanupPath>(dir_);
  staged_ = (fs::path(dir_) / target.filename()).string();
}

AtomicFileSet::~AtomicFileSet() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

void AtomicFileSet::commit() {
  const auto bad = [&](const std::string& reason) { throw InputError(path_, field_, reason); };
  std::error_code ec;
  if (!fs::is_regular_file(staged_, ec)) bad("cannot write: nothing was written");
  if (in_place_) {
    writeFileInPlace(path_, staged_);
    return;
  }
  const fs::path file_name = fs::path(staged_).filename();
  // Side files first, the main file last: a main file never refers to a missing side file.
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    if (entry.path().filename() != file_name) files.push_back(entry.path());
  }
  if (ec) bad("cannot write: " + ec.message());
  std::sort(files.begin(), files.end());
  files.push_back(staged_);
  for (const auto& f : files) {
    if (const int err = syncFile(f.string())) bad("cannot write '" + f.string() + "': fsync failed: " + errnoText(err));
  }
  const std::string dir = directoryOf(path_);
  for (const auto& f : files) {
    const fs::path dest = fs::path(dir) / f.filename();
    if (std::rename(f.c_str(), dest.c_str()) != 0) {
      const int err = errno;
      bad("cannot write '" + dest.string() + "': " + errnoText(err));
    }
  }
  syncDirectory(dir);
}

}  // namespace ezlift::io
