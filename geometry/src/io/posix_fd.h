#pragma once
// Internal to the I/O layer (geometry/src/io): an owned file descriptor and errno texts.

#include <unistd.h>

#include <string>
#include <system_error>

#include "ezlift/io/input_error.h"

namespace ezlift::io::detail {

inline std::string errnoText(int err) { return std::error_code(err, std::generic_category()).message(); }

/// Throws InputError(path, "(file)", reason): a file that cannot be read or written.
[[noreturn]] inline void failFile(const std::string& path, const std::string& reason) {
  throw InputError(path, "(file)", reason);
}

/// Closes the descriptor on destruction unless close() was called.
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

/// Writes all of `data` (retrying on EINTR and short writes). Returns 0, or the errno.
int writeAll(int fd, const char* data, std::size_t size);

}  // namespace ezlift::io::detail
