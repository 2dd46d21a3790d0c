#pragma once
/// \file text_file.h
/// Reading and atomically writing the small text files ezlift uses (scenarios, paths, reports).
/// Both functions are thread-safe (concurrent writes must target different paths).

#include <cstddef>
#include <string>

namespace ezlift::geometry {

/// Reads a whole regular file (or a pipe or character device, e.g. `<(command)` or
/// /dev/stdin, until end of file). Never blocks on opening: a FIFO that no process writes to
/// reads as empty. Throws ezlift::InputError(path, "(file)", reason) when it is missing,
/// unreadable, a directory or socket, empty, or larger than `max_bytes`.
std::string readTextFile(const std::string& path, std::size_t max_bytes = std::size_t{64} << 20);

/// Writes `text` to `path` through a fresh temporary file in the same directory, fsync'ed and
/// renamed over the target, so readers see the old file or the whole new one and a failure
/// leaves nothing behind. An existing character device or FIFO (/dev/null, /dev/stdout, a pipe
/// with a reader), and anything under /dev/ or /proc/, is written in place instead (never
/// replaced; a FIFO without a reader is an error, not a wait). Throws
/// ezlift::InputError(path, "(file)", reason) for a missing or unwritable directory, a
/// directory or other non-regular file as target, or any write failure.
void writeTextFileAtomically(const std::string& path, const std::string& text);

/// How an output file is written (the rule of writeTextFileAtomically, shared by every output
/// of ezlift, mesh exports included).
enum class OutputKind {
  kReplace,  ///< a regular file (or none yet): written to a temporary name and renamed over it
  kInPlace,  ///< an existing character device or FIFO, or anything under /dev/ or /proc/
};

/// Checks, without writing anything, that `path` can be written under the rules of
/// writeTextFileAtomically, so that a command can refuse a bad output before its work. Throws
/// ezlift::InputError(path, field, reason) for an empty or directory name, a directory, a
/// non-regular file other than a device or FIFO, a new file under /dev/ or /proc/, or a missing,
/// non-directory or unwritable parent directory. (A FIFO's reader is only checked when writing:
/// opening it here would end the reader's input.)
OutputKind checkOutputFile(const std::string& path, const std::string& field = "(file)");

/// Copies the bytes of `source_file` into the existing device or FIFO `path` (an
/// OutputKind::kInPlace target), in place; a FIFO without a reader is an error, not a wait.
/// Throws ezlift::InputError(path, "(file)", reason) on failure.
void writeFileInPlace(const std::string& path, const std::string& source_file);

}  // namespace ezlift::geometry
