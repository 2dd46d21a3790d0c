#pragma once
/// \file text_file.h
/// Reading and atomically writing the small text files ezlift uses (scenarios, paths, reports).
/// Both functions are thread-safe (concurrent writes must target different paths).

#include <cstddef>
#include <string>

namespace ezlift::geometry {

/// Reads a whole regular file. Throws ezlift::InputError(path, "(file)", reason) when it is
/// missing, unreadable, a directory, empty, or larger than `max_bytes`.
std::string readTextFile(const std::string& path, std::size_t max_bytes = std::size_t{64} << 20);

/// Writes `text` to `path` through a fresh temporary file in the same directory, fsync'ed and
/// renamed over the target, so readers see the old file or the whole new one and a failure
/// leaves nothing behind. Throws ezlift::InputError(path, "(file)", reason) for a missing or
/// unwritable directory, a directory as target, or any write failure.
void writeTextFileAtomically(const std::string& path, const std::string& text);

}  // namespace ezlift::geometry
