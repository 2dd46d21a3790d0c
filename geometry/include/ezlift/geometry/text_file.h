#pragma once
/// \file text_file.h
/// Deprecated location: reading and atomically writing files is the I/O layer,
/// ezlift/io/text_file.h and ezlift/io/atomic_file.h. These names only forward to it (kept for
/// the sources not yet converted).

#include <string>

#include "ezlift/io/atomic_file.h"
#include "ezlift/io/text_file.h"

namespace ezlift::geometry {

using io::checkOutputFile;
using io::OutputKind;
using io::readTextFile;
using io::writeFileInPlace;
/// io::writeFileAtomically.
inline void writeTextFileAtomically(const std::string& path, const std::string& text) {
  io::writeFileAtomically(path, text);
}

}  // namespace ezlift::geometry
