// Header checks of mesh files before assimp reads them (mesh_input_guards.h).
#include "mesh_input_guards.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#include "ezlift/io/input_error.h"
#include "mesh_io_detail.h"

namespace ezlift::meshes::detail {

namespace fs = std::filesystem;

namespace {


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

}  // namespace

/// A strict check of a PLY header before assimp sees the file. assimp 5.2's PLY reader loops
/// forever on some malformed headers (found by fuzzing: an "element" line with a non-numeric
/// count), so a file that starts with "ply" must have a well-formed header: "ply", one "format"
/// line, "comment"/"obj_info" lines, "element NAME COUNT" lines each followed by "property TYPE
/// NAME" or "property list TYPE TYPE NAME" lines, and "end_header", all printable ASCII; and the
/// element counts must fit in the file (at least one byte per element). Throws InputError.
void checkPlyHeader(const std::string& path, const std::string& head, std::uintmax_t file_size) {
  const auto bad = [&](const std::string& why) { throw InputError(path, kFileField, "malformed PLY header: " + why); };
  static const char* const kTypes[] = {"char",  "uchar",  "short",  "ushort",  "int",     "uint",
                                       "float", "double", "int8",   "uint8",   "int16",   "uint16",
                                       "int32", "uint32", "float32", "float64"};
  const auto is_type = [](const std::string& t) {
    return std::any_of(std::begin(kTypes), std::end(kTypes), [&](const char* k) { return t == k; });
  };
  std::size_t pos = 0;
  int line_no = 0;
  bool have_format = false, have_element = false;
  std::uintmax_t elements = 0;
  for (;;) {
    const std::size_t nl = head.find('\n', pos);
    if (nl == std::string::npos) bad("no end_header within the first " + std::to_string(head.size()) + " bytes");
    std::string line = head.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    for (const char c : line) {
      if (!(c == '\t' || (c >= 32 && c < 127))) bad("line " + std::to_string(line_no) + " has a non-printable byte");
    }
    std::vector<std::string> tok;
    for (std::size_t i = 0; i < line.size();) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
      if (j > i) tok.push_back(line.substr(i, j - i));
      i = j;
    }
    const std::string where = "line " + std::to_string(line_no) + " ('" + line.substr(0, 40) + "')";
    if (line_no == 1) {
      if (tok.size() != 1 || tok[0] != "ply") bad("the first line must be 'ply'");
      continue;
    }
    if (tok.empty()) bad(where + " is empty");
    const std::string& key = tok[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (have_format || tok.size() != 3 ||
          (tok[1] != "ascii" && tok[1] != "binary_little_endian" && tok[1] != "binary_big_endian") || tok[2] != "1.0") {
        bad(where + ": expected one 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      }
      have_format = true;
    } else if (key == "element") {
      if (tok.size() != 3 || tok[2].empty() || tok[2].size() > 12 ||
          tok[2].find_first_not_of("0123456789") != std::string::npos) {
        bad(where + ": expected 'element NAME COUNT'");
      }
      // assimp may read digits inside the name as the count (found by fuzzing: the name
      // "4444…4444vertex" made it ask for 11 GB): every run of digits on the line must fit too.
      for (std::size_t i = 0; i < line.size();) {
        if (!std::isdigit(static_cast<unsigned char>(line[i]))) {
          ++i;
          continue;
        }
        i = checkCountFits(line, i, file_size, [&](const std::string& why) { bad(where + ": " + why); });
      }
      elements += std::stoull(tok[2]);
      have_element = true;
    } else if (key == "property") {
      const bool ok = have_element && ((tok.size() == 3 && is_type(tok[1])) ||
                                       (tok.size() == 5 && tok[1] == "list" && is_type(tok[2]) && is_type(tok[3])));
      if (!ok) bad(where + ": expected 'property TYPE NAME' or 'property list TYPE TYPE NAME' after an element");
    } else if (key == "end_header") {
      if (tok.size() != 1) bad(where + ": extra tokens after end_header");
      break;
    } else {
      bad(where + ": unknown keyword '" + key.substr(0, 20) + "'");
    }
  }
  if (!have_format) bad("no format line");
  if (elements > file_size) {
    bad("the header declares " + std::to_string(elements) + " elements but the file has only " +
        std::to_string(file_size) + " bytes");
  }
}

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

bool endsWithOffExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".off";
}

}  // namespace ezlift::meshes::detail
