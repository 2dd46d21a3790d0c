// The one atomic writer (ezlift/io/atomic_file.h): single files and file sets are replaced whole
// or not at all, and nothing temporary is left behind.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "ezlift/io/atomic_file.h"
#include "ezlift/io/input_error.h"
#include "ezlift/io/text_file.h"

using namespace ezlift::io;
namespace fs = std::filesystem;

namespace {

class ScratchDir {
 public:
  ScratchDir() {
    static int n = 0;
    path_ = fs::temp_directory_path() / ("ezlift_atomic_file_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(path_), fs::directory_iterator()));
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(AtomicFile, WritesAndReplacesAFileLeavingNothingElse) {
  ScratchDir d;
  writeFileAtomically(d.file("a.txt"), "first\n");
  EXPECT_EQ(contents(d.file("a.txt")), "first\n");
  writeFileAtomically(d.file("a.txt"), "second\n");
  EXPECT_EQ(readTextFile(d.file("a.txt")), "second\n");
  EXPECT_EQ(d.entries(), 1u);
}

TEST(AtomicFile, ABadTargetIsAnInputErrorAndWritesNothing) {
  ScratchDir d;
  try {
    writeFileAtomically(d.file("no/such/dir/a.txt"), "x");
    ADD_FAILURE() << "wrote into a missing directory";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "(file)");
    EXPECT_NE(e.reason().find("directory does not exist"), std::string::npos) << e.what();
  }
  EXPECT_THROW(writeFileAtomically(d.path().string(), "x"), InputError);  // a directory
  EXPECT_EQ(d.entries(), 0u);
}

TEST(AtomicFile, WritesDevicesInPlace) {
  writeFileAtomically("/dev/null", "discarded");
  AtomicFileSet set("/dev/null", "--output");
  EXPECT_TRUE(set.inPlace());
  std::ofstream(set.stagedPath()) << "discarded";
  set.commit();
}

TEST(AtomicFileSet, CommitMovesTheMainFileAndItsSideFiles) {
  ScratchDir d;
  {
    AtomicFileSet set(d.file("scene.gltf"), "--output");
    EXPECT_FALSE(set.inPlace());
    EXPECT_EQ(fs::path(set.stagedPath()).filename(), "scene.gltf");
    std::ofstream(set.stagedPath()) << "main";
    std::ofstream((fs::path(set.stagedPath()).parent_path() / "scene.bin").string()) << "side";
    EXPECT_FALSE(fs::exists(d.file("scene.gltf")));  // nothing visible before commit()
    set.commit();
  }
  EXPECT_EQ(contents(d.file("scene.gltf")), "main");
  EXPECT_EQ(contents(d.file("scene.bin")), "side");
  EXPECT_EQ(d.entries(), 2u);  // the staging directory is gone
}

TEST(AtomicFileSet, WithoutCommitNothingIsLeftAndTheOldFileStays) {
  ScratchDir d;
  writeFileAtomically(d.file("m.obj"), "old");
  {
    AtomicFileSet set(d.file("m.obj"), "--output");
    std::ofstream(set.stagedPath()) << "half";
  }  // e.g. the producer threw
  EXPECT_EQ(contents(d.file("m.obj")), "old");
  EXPECT_EQ(d.entries(), 1u);
  AtomicFileSet empty(d.file("n.obj"), "--output");
  try {
    empty.commit();
    ADD_FAILURE() << "committed a file that was never written";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), d.file("n.obj") + ": --output: cannot write: nothing was written");
  }
}

TEST(AtomicFileSet, AnUnwritableDirectoryIsAnInputErrorNamingTheField) {
  ScratchDir d;
  // A "directory" that is a regular file cannot be staged in, not even by root (ENOTDIR).
  std::ofstream(d.file("plain")) << "x";
  try {
    AtomicFileSet set(d.file("plain") + "/m.obj", "--output");
    ADD_FAILURE() << "staged inside a regular file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--output");
  }
  if (::geteuid() != 0) {  // root writes into read-only directories
    fs::permissions(d.path(), fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_THROW(AtomicFileSet(d.file("m.obj"), "--output"), InputError);
    fs::permissions(d.path(), fs::perms::owner_all);
  }
}
