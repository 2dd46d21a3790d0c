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

}  // namespace ezlift::geometry
