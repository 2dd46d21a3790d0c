// Header checks of mesh files before assimp reads them (mesh_input_guards.h).
#include "mesh_input_guards.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include <assimp/BaseImporter.h>
#include <assimp/Importer.hpp>

#include "ezlift/io/input_error.h"
#include "mesh_io_detail.h"

namespace ezlift::meshes::detail {

namespace fs = std::filesystem;

/// A check of an OFF header before assimp sees the file. assimp 5.2's OFF reader sizes its
/// arrays from the header's vertex and face counts (parsed as 32-bit unsigned, wrapping on
/// overflow) before reading any of them: a 307-byte file declaring a 46-digit face count made it
/// ask for 7.6 GB, and "OFF555555555555555" (no space after the keyword) 18 GB (both found by
/// fuzzing). So, not relying on how assimp splits tokens: the first three runs of decimal digits
/// outside '#' comments (the counts, or a digit of a keyword such as "4OFF" and two counts) must
/// each be at most 10 digits and fit in the file (at least one byte per vertex or face).
/// Throws InputError.
void checkOffHeader(const std::string& path, const std::string& head, std::uintmax_t file_size) {
  std::size_t pos = 0;
  bool line_start = true;
  for (int run = 0; run < 3 && pos < head.size();) {
    const char c = head[pos];
    if (line_start && c == '#') {  // a comment line
      while (pos < head.size() && head[pos] != '\n') ++pos;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      line_start = line_start || c == '\n';
      ++pos;
      continue;
    }
    line_start = false;
    if (!std::isdigit(static_cast<unsigned char>(c))) {
      ++pos;
      continue;
    }
    pos = checkCountFits(head, pos, file_size, [&](const std::string& why) {
      throw InputError(path, kFileField, "malformed OFF header: " + why);
    });
    ++run;
  }
}

/// A binary glTF (GLB) container's lengths checked against the file before assimp sees it:
/// assimp 5.2 allocates a chunk's declared length before reading it, so a 4 KB file declaring a
/// 1.9 GB JSON chunk took 1.8 GB of memory (found by fuzzing). The 12-byte header's total
/// length and every 8-byte chunk header's length must fit in the file. Throws InputError.
void checkGlbHeader(const std::string& path, std::uintmax_t file_size) {
  const auto bad = [&](const std::string& why) { throw InputError(path, kFileField, "malformed GLB: " + why); };
  std::ifstream in(path, std::ios::binary);
  const auto u32 = [&](std::uint64_t offset, std::uint32_t* out) {
    unsigned char b[4];
    in.seekg(static_cast<std::streamoff>(offset));
    if (!in.read(reinterpret_cast<char*>(b), 4)) return false;
    *out = static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
           static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
    return true;
  };
  std::uint32_t total = 0;
  if (file_size < 12 || !u32(8, &total)) bad("shorter than its 12-byte header");
  if (total > file_size) {
    bad("declares " + std::to_string(total) + " bytes, the file has " + std::to_string(file_size));
  }
  std::uint32_t version = 0;
  (void)u32(4, &version);
  if (version == 1) {  // glTF 1.0 binary: a 20-byte header whose content length follows the total
    std::uint32_t content = 0;
    if (total < 20 || !u32(12, &content) || content > total - 20) bad("content length past the end of the file");
    return;
  }
  for (std::uint64_t pos = 12; pos + 8 <= total;) {
    std::uint32_t length = 0;
    if (!u32(pos, &length)) bad("truncated chunk header at byte " + std::to_string(pos));
    if (length > total - pos - 8) {
      bad("chunk at byte " + std::to_string(pos) + " declares " + std::to_string(length) + " bytes, past the end of the file");
    }
    pos += 8 + static_cast<std::uint64_t>(length);
  }
}

void checkAReaderOfTheExtensionRecognisesIt(const Assimp::Importer& importer, const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  if (ext.size() < 2) return;  // no extension: assimp sniffs the content (documented)
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  ext.erase(0, 1);
  std::vector<Assimp::BaseImporter*> claimants;
  for (std::size_t i = 0; i < importer.GetImporterCount(); ++i) {
    Assimp::BaseImporter* reader = importer.GetImporter(i);
    std::set<std::string> extensions;
    reader->GetExtensionList(extensions);
    if (extensions.count(ext) > 0) claimants.push_back(reader);
  }
  if (claimants.size() < 2) return;  // one reader (assimp uses it, whatever the content) or none
  const bool recognised = std::any_of(claimants.begin(), claimants.end(), [&](const Assimp::BaseImporter* reader) {
    return reader->CanRead(path, importer.GetIOHandler(), true);
  });
  if (!recognised) {
    throw InputError(path, kFileField, "not a ." + ext + " file: none of the readers of ." + ext + " recognises it");
  }
}

bool endsWithOffExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".off";
}

}  // namespace ezlift::meshes::detail
