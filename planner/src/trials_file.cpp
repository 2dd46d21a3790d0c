#include "ezlift/planner/trials_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ezlift/geometry/input_error.h"

namespace ezlift::planner::detail {

namespace {

std::mutex& appendMutex() {
  static std::mutex m;
  return m;
}

bool validJson(const std::string& line) { return nlohmann::json::accept(line); }

}  // namespace

TrialsFileContents readTrialsFile(const std::string& path) {
  TrialsFileContents out;
  std::ifstream in(path, std::ios::binary);
  if (!in) return out;
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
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

TrialsFileAppender::TrialsFileAppender(const std::string& path) : path_(path) {
  existing_ = readTrialsFile(path);
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path, "(file)", std::string("cannot open for appending: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) == 0 && static_cast<std::size_t>(st.st_size) != existing_.valid_bytes) {
    if (::ftruncate(fd_, static_cast<off_t>(existing_.valid_bytes)) != 0) {
      const int e = errno;
      ::close(fd_);
      throw InputError(path, "(file)", std::string("cannot cut off the partial last line: ") + std::strerror(e));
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
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd_, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path_, "(file)", std::string("write failed: ") + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fdatasync(fd_) != 0) throw InputError(path_, "(file)", std::string("fdatasync failed: ") + std::strerror(errno));
}

DirectoryLock::DirectoryLock(const std::string& dir) {
  const std::string path = dir + "/lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(dir, "(lock)", std::string("cannot create the lock file: ") + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(dir, "(lock)", "another ezlift montecarlo process is using this directory");
  }
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace ezlift::planner::detail
