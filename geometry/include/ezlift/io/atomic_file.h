#pragma once
/// \file atomic_file.h
/// The one way ezlift writes its outputs: readers see the old file(s) or the whole new one(s),
/// and a failure or a termination signal leaves nothing half-written behind. The target follows
/// checkOutputFile (io/text_file.h): a regular file (or none yet) is written under a temporary
/// name in its own directory, fsync'ed, renamed over it, and the directory fsync'ed; an existing
/// character device or FIFO (/dev/null, /dev/stdout, a pipe with a reader) is written in place.
/// Thread-safe as long as concurrent writers target different paths.

#include <memory>
#include <string>

namespace ezlift::geometry {
class TerminationCleanupPath;
}

namespace ezlift::io {

/// Writes `bytes` to `path` atomically (see above). Throws InputError(path, "(file)", reason)
/// for a missing or unwritable directory, a directory or other non-regular file as target, a FIFO
/// without a reader, or any write failure.
void writeFileAtomically(const std::string& path, const std::string& bytes);

/// A set of files produced together (a main file and the side files beside it, e.g. a .gltf and
/// its .bin; or a file a child process writes), staged in a fresh private directory beside the
/// target and moved into place by commit(). Not copyable; one thread at a time.
class AtomicFileSet {
 public:
  /// Checks `path` (checkOutputFile(path, field)) and creates the staging directory: beside the
  /// target, or in the temporary directory for an in-place target. It is registered for removal
  /// on a termination signal. Throws InputError(path, field, "cannot write in directory 'DIR':
  /// ...") when it cannot be created.
  AtomicFileSet(const std::string& path, const std::string& field = "(file)");
  /// Removes the staging directory with whatever is still in it (all of it unless committed).
  ~AtomicFileSet();
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;

  /// Where the producer writes the main file: the staging directory / the target's file name.
  /// Side files go beside it, under the names they are to have beside the target.
  const std::string& stagedPath() const { return staged_; }
  /// True when the target is a device or FIFO, written in place by commit() (main file only).
  bool inPlace() const { return in_place_; }

  /// fsyncs every staged file, renames the side files (in name order) and then the main file
  /// into the target's directory (so a main file never refers to a missing side file), and
  /// fsyncs that directory; for an in-place target copies the main file into it. Throws
  /// InputError(path, field, reason) when the main file was not produced or a step fails (files
  /// already moved stay; the main file is moved last).
  void commit();

 private:
  std::string path_;
  std::string field_;
  std::string dir_;       ///< the staging directory
  std::string staged_;    ///< dir_ / the target's file name
  bool in_place_ = false;
  std::unique_ptr<geometry::TerminationCleanupPath> cleanup_;  ///< removes dir_ on a termination signal
};

}  // namespace ezlift::io
