#pragma once
// Private to ezlift::meshes: checks of a mesh file's header before assimp reads it. assimp sizes
// its arrays by the counts a header declares before it reads the data, so a 100-byte file
// declaring 10^9 vertices makes it allocate gigabytes (docs/design_notes.md); each check throws
// InputError(path, "<file>", reason) for a count that cannot fit in the file.

#include <cstdint>
#include <string>

namespace ezlift::meshes::detail {

/// PLY: every element count of the header (`head`: the file's first bytes) fits in `file_size`.
void checkPlyHeader(const std::string& path, const std::string& head, std::uintmax_t file_size);
/// OFF: the vertex, face and edge counts fit in `file_size`.
void checkOffHeader(const std::string& path, const std::string& head, std::uintmax_t file_size);
/// GLB: every chunk's declared length lies inside the file.
void checkGlbHeader(const std::string& path, std::uintmax_t file_size);
/// The path's extension is .off (any case).
bool endsWithOffExtension(const std::string& path);

}  // namespace ezlift::meshes::detail
