#pragma once
/// \file trials_file.h
/// An append-only JSON-lines results file that survives being killed at any moment.
///
/// Each record is one line written with a single write(2) on an O_APPEND descriptor and
/// fdatasync'ed before append() returns, so after SIGKILL (or power loss) the file holds every
/// appended line whole, plus at most one partial last line. Opening for appending detects such a
/// last line (no final newline, or not valid JSON) and cuts it off, so its record is redone. A
/// malformed line that is *not* the last one cannot come from an interrupted append: that is an
/// InputError (the file was edited or damaged), never silently skipped.
///
/// Not safe for several writers: DirectoryLock (below) keeps a second process out.

#include <cstddef>
#include <string>
#include <vector>

namespace ezlift::study {

/// Largest trials or study file read (256 MiB; sizes of real studies: docs/montecarlo.md): a
/// larger one is refused before it is read.
inline constexpr std::size_t kMaxTrialsFileBytes = std::size_t{256} << 20;

/// The complete lines of a JSON-lines file (without newlines), each a valid JSON value.
struct TrialsFileContents {
  std::vector<std::string> lines;          ///< the complete lines, in file order
  bool dropped_partial_last_line = false;  ///< a truncated or corrupt last line was found
  std::size_t valid_bytes = 0;             ///< length of the prefix made of the complete lines
};

/// Splits the text of a JSON-lines file into its complete lines (see TrialsFileContents). Throws
/// InputError(path, "line K", reason) for a malformed line other than the last. Pure.
TrialsFileContents parseTrialsText(const std::string& text, const std::string& path);

/// Reads `path` (missing file: empty) with parseTrialsText. Throws InputError(path, "(file)",
/// reason with the failing call's errno) when it exists but cannot be read (e.g. permission
/// denied) or is not a regular file, and parseTrialsText's errors.
TrialsFileContents readTrialsFile(const std::string& path);

/// fsyncs the directory holding `path` (a new file's directory entry). Throws
/// InputError(dir, "(directory)", reason with errno); a file system that cannot sync
/// directories (EINVAL) is accepted.
void syncDirectoryOf(const std::string& path);

/// Appends lines to a JSON-lines file. Constructing it truncates the file to its complete lines
/// (see readTrialsFile; the file is created when missing, and its directory entry synced).
/// Throws InputError(path, "(file)", ...) naming the failing call's errno when the file cannot be
/// opened, cut or written.
class TrialsFileAppender {
 public:
  /// Opens (or creates) `path` for appending, cutting off a partial last line.
  explicit TrialsFileAppender(const std::string& path);
  ~TrialsFileAppender();
  TrialsFileAppender(const TrialsFileAppender&) = delete;
  TrialsFileAppender& operator=(const TrialsFileAppender&) = delete;

  /// The lines present when the file was opened (after dropping a partial last line).
  const TrialsFileContents& existing() const { return existing_; }
  /// Appends `line` (must not contain a newline) and a newline, durably. Thread-safe. When a
  /// write or fdatasync fails, the partial line is cut off and every later append throws too
  /// (so no record lands after a torn one).
  void append(const std::string& line);

 private:
  std::string path_;
  int fd_ = -1;
  TrialsFileContents existing_;
  std::size_t size_ = 0;  // bytes of complete records in the file
  bool failed_ = false;   // an append failed
};

/// An exclusive advisory lock (flock) on DIR/lock, held for the object's lifetime: two runs on
/// the same directory cannot interleave their writes. Never waits: throws InputError(dir,
/// "(lock)", ...) when another process holds it (naming its pid, which the holder writes into
/// DIR/lock for that message only), or with errno when the lock file cannot be created or locked.
/// Take it before writing anything into DIR (protocol.json included).
class DirectoryLock {
 public:
  /// Takes the lock on DIR/lock (created when missing); released by the destructor.
  explicit DirectoryLock(const std::string& dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace ezlift::study
