#pragma once
/// \file text_file.h
/// Reading the files ezlift is given, and the rule every output follows (checkOutputFile).
/// Writing is io/atomic_file.h. All functions are thread-safe.

#include <cstddef>
#include <string>

namespace ezlift::io {

/// Reads a whole regular file (or a pipe or character device, e.g. `<(command)` or
/// /dev/stdin, until end of file). Never blocks on opening: a FIFO that no process writes to
/// reads as empty. Throws InputError(path, "(file)", reason) when it is missing, unreadable, a
/// directory or socket, empty, or larger than `max_bytes`.
std::string readTextFile(const std::string& path, std::size_t max_bytes = std::size_t{64} << 20);

/// How an output file is written (the rule of every output of ezlift, mesh exports included).
enum class OutputKind {
  kReplace,  ///< a regular file (or none yet): written to a temporary name and renamed over it
  kInPlace,  ///< an existing character device or FIFO, or anything under /dev/ or /proc/
};

/// Checks, without writing anything, that `path` can be written under the rules of
/// writeFileAtomically, so that a command can refuse a bad output before its work. Throws
/// InputError(path, field, reason) for an empty or directory name, a directory, a non-regular
/// file other than a device or FIFO, a new file under /dev/ or /proc/, or a missing,
/// non-directory or unwritable parent directory. (A FIFO's reader is only checked when writing:
/// opening it here would end the reader's input.)
OutputKind checkOutputFile(const std::string& path, const std::string& field = "(file)");

/// Copies the bytes of `source_file` into the existing device or FIFO `path` (an
/// OutputKind::kInPlace target), in place; a FIFO without a reader is an error, not a wait.
/// Throws InputError(path, "(file)", reason) on failure.
void writeFileInPlace(const std::string& path, const std::string& source_file);

}  // namespace ezlift::io
