#pragma once
// Private to ezlift::meshes: checks of a mesh file before assimp reads it. assimp sizes its
// arrays by the counts a file declares before it reads the data, so a 100-byte file declaring
// 10^9 vertices makes it allocate gigabytes (docs/design_notes.md); each check throws
// InputError(path, "<file>", reason) for a count that cannot fit in the file.

#include <cctype>
#include <cstdint>
#include <string>

namespace Assimp {
class Importer;
}

namespace ezlift::meshes::detail {

/// The run of decimal digits starting at `begin` in `text`, read as a count the way assimp reads
/// header counts (it sizes arrays by them before reading the data): calls `fail` (which must
/// throw) unless the run has at most 10 digits and its value fits in `file_size` bytes (at
/// least one byte per element). Returns the position after the run.
template <typename Fail>
std::size_t checkCountFits(const std::string& text, std::size_t begin, std::uintmax_t file_size, Fail fail) {
  std::size_t end = begin;
  while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) ++end;
  const std::string count = text.substr(begin, end - begin);
  if (count.size() > 10 || std::stoull(count) > file_size) {
    fail("the count '" + count.substr(0, 24) + (count.size() > 24 ? "..." : "") + "' does not fit in the file's " +
         std::to_string(file_size) + " bytes");
  }
  return end;
}

/// PLY (ply_input_guard.cpp): a strict header whose element counts fit in `file_size` (`head`:
/// the file's first bytes, holding the whole header), and a body, read from `path`, whose every
/// list count assimp will read counts values the file holds.
void checkPly(const std::string& path, const std::string& head, std::uintmax_t file_size);
/// OFF: the vertex, face and edge counts fit in `file_size`.
void checkOffHeader(const std::string& path, const std::string& head, std::uintmax_t file_size);
/// GLB: every chunk's declared length lies inside the file.
void checkGlbHeader(const std::string& path, std::uintmax_t file_size);
/// When several of `importer`'s readers claim the path's extension (.gltf and .glb: glTF 1 and
/// glTF 2), one of them must recognise the content. Otherwise assimp tries every reader it has
/// on the file (found by fuzzing: a .glb holding "OFF5555…" went to the OFF reader, which asked
/// for 18 GB), so the file is refused.
void checkAReaderOfTheExtensionRecognisesIt(const Assimp::Importer& importer, const std::string& path);
/// The path's extension is .off (any case).
bool endsWithOffExtension(const std::string& path);

}  // namespace ezlift::meshes::detail
