// A PLY file checked before assimp reads it (mesh_input_guards.h): its header, and its body's
// list counts.
//
// Why the body too: assimp 5.2's PLY reader resizes each list to the count it reads before it
// reads the list's values. An ASCII count is parsed as a 32-bit unsigned whatever the declared
// count type (a 33-digit count wraps to ~4.6e8) and a binary int/uint count can be 4e9, so one
// face line of a 565-byte file made it allocate 3.7 GB (found by fuzzing). The checks below bound
// every count assimp will read by what the file can hold. They accept only files whose structure
// assimp reads the way the PLY format defines it, so that the counts checked are the ones assimp
// reads: anything else is refused with the line or byte at fault.
#include "mesh_input_guards.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "ezlift/io/input_error.h"
#include "mesh_io_detail.h"

namespace ezlift::meshes::detail {

namespace {

enum class PlyType { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

struct PlyProperty {
  bool is_list = false;
  PlyType count_type = PlyType::kUInt8;  // lists only
  PlyType value_type = PlyType::kFloat32;
};

struct PlyElement {
  std::string name;
  std::uintmax_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::uintmax_t body_offset = 0;  ///< where assimp starts reading the body, in bytes
  int body_first_line = 0;         ///< the body's first line number (ASCII)
};

/// The type names assimp 5.2 knows (PlyParser.cpp, ParseDataType), or false.
bool plyTypeNamed(const std::string& name, PlyType* type) {
  static const struct {
    const char* name;
    PlyType type;
  } kTypes[] = {{"char", PlyType::kInt8},      {"int8", PlyType::kInt8},     {"uchar", PlyType::kUInt8},
                {"uint8", PlyType::kUInt8},    {"short", PlyType::kInt16},   {"int16", PlyType::kInt16},
                {"ushort", PlyType::kUInt16},  {"uint16", PlyType::kUInt16}, {"int", PlyType::kInt32},
                {"int32", PlyType::kInt32},    {"uint", PlyType::kUInt32},   {"uint32", PlyType::kUInt32},
                {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
                {"float64", PlyType::kFloat64}};
  for (const auto& t : kTypes) {
    if (name == t.name) {
      *type = t.type;
      return true;
    }
  }
  return false;
}

bool isIntegerType(PlyType t) { return t != PlyType::kFloat32 && t != PlyType::kFloat64; }
bool isSignedType(PlyType t) { return t == PlyType::kInt8 || t == PlyType::kInt16 || t == PlyType::kInt32; }

std::size_t byteSize(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUInt8: return 1;
    case PlyType::kInt16:
    case PlyType::kUInt16: return 2;
    case PlyType::kInt32:
    case PlyType::kUInt32:
    case PlyType::kFloat32: return 4;
    case PlyType::kFloat64: return 8;
  }
  return 8;
}

/// Element names whose count assimp 5.2 reads from the "element" line (PlyParser.cpp,
/// Element::ParseSemantic). For any other name it reads the count from the name's own leading
/// digits (usually none: zero instances) and then reads that element's data as the next
/// element's, so such elements must have no instances.
bool assimpKnowsElement(const std::string& name) {
  return name == "vertex" || name == "face" || name == "tristrips" || name == "edge" || name == "material";
}

std::vector<std::string> splitOnBlanks(const std::string& line) {
  std::vector<std::string> tok;
  for (std::size_t i = 0; i < line.size();) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) tok.push_back(line.substr(i, j - i));
    i = j;
  }
  return tok;
}

bool allDigits(const std::string& s, std::size_t from = 0) {
  return from < s.size() && std::all_of(s.begin() + static_cast<std::ptrdiff_t>(from), s.end(),
                                        [](char c) { return c >= '0' && c <= '9'; });
}

/// A token that assimp's integer parser (strtoul10, or strtol10 for signed types) reads whole.
bool isIntegerToken(const std::string& t, bool is_signed) {
  const std::size_t from = is_signed && !t.empty() && (t[0] == '+' || t[0] == '-') ? 1 : 0;
  return allDigits(t, from);
}

/// A token that assimp's real parser (fast_atoreal_move) reads whole: [+-]? then nan, inf,
/// infinity (any case), or digits with an optional '.' or ',' fraction (or a fraction alone),
/// then an optional exponent.
bool isRealToken(const std::string& t) {
  std::size_t i = (!t.empty() && (t[0] == '+' || t[0] == '-')) ? 1 : 0;
  std::string rest = t.substr(i);
  for (char& c : rest) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (rest == "nan" || rest == "inf" || rest == "infinity") return true;
  const auto digit = [&](std::size_t k) { return k < t.size() && t[k] >= '0' && t[k] <= '9'; };
  const std::size_t int_begin = i;
  while (digit(i)) ++i;
  const bool int_digits = i > int_begin;
  if (i < t.size() && (t[i] == '.' || t[i] == ',') && digit(i + 1)) {
    ++i;
    while (digit(i)) ++i;
  } else if (int_digits && i < t.size() && t[i] == '.') {
    ++i;  // "1." : assimp eats a trailing dot
  } else if (!int_digits) {
    return false;
  }
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    if (!digit(i)) return false;
    while (digit(i)) ++i;
  }
  return i == t.size();
}

/// The header, read strictly (see checkPly). `bad` throws.
template <typename Bad>
PlyHeader parsePlyHeader(const std::string& head, std::uintmax_t file_size, Bad bad) {
  PlyHeader header;
  std::size_t pos = 0;
  int line_no = 0;
  bool have_format = false;
  bool in_element = false;  // property lines may follow
  std::uintmax_t elements = 0;
  for (;;) {
    const std::size_t nl = head.find('\n', pos);
    if (nl == std::string::npos) bad("no end_header within the first " + std::to_string(head.size()) + " bytes");
    std::string line = head.substr(pos, nl - pos);
    const bool crlf = !line.empty() && line.back() == '\r';
    if (crlf) line.pop_back();
    pos = nl + 1;
    ++line_no;
    for (const char c : line) {
      if (!(c == '\t' || (c >= 32 && c < 127))) bad("line " + std::to_string(line_no) + " has a non-printable byte");
    }
    const std::vector<std::string> tok = splitOnBlanks(line);
    const std::string where = "line " + std::to_string(line_no) + " ('" + line.substr(0, 40) + "')";
    if (line_no == 1) {
      if (tok.size() != 1 || tok[0] != "ply") bad("the first line must be 'ply'");
      continue;
    }
    if (line_no == 2) {  // assimp reads the format from the second line, and only there
      if (tok.size() != 3 || tok[0] != "format" || tok[2] != "1.0" ||
          (tok[1] != "ascii" && tok[1] != "binary_little_endian" && tok[1] != "binary_big_endian")) {
        bad(where + ": the second line must be 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      }
      header.format = tok[1] == "ascii" ? PlyFormat::kAscii
                      : tok[1] == "binary_little_endian" ? PlyFormat::kBinaryLittleEndian
                                                         : PlyFormat::kBinaryBigEndian;
      have_format = true;
      continue;
    }
    if (tok.empty()) bad(where + " is empty");
    const std::string& key = tok[0];
    if (key == "comment" || key == "obj_info") {
      // assimp 5.2.5 ends an element's property list at any other line, so a property after a
      // comment or obj_info line would not be the element's (its PlyParser reads "comment" as
      // "element": the properties go to a nameless element).
      in_element = false;
      // That nameless element's count is the digits after the comment's first word if that word
      // is an element name, else the first word's own leading digits: it must have no instances.
      if (key == "comment" && tok.size() > 1) {
        const std::size_t w = assimpKnowsElement(tok[1]) ? 2 : 1;
        const std::string digits = w < tok.size() ? tok[w].substr(0, tok[w].find_first_not_of("0123456789")) : "";
        if (digits.find_first_not_of('0') != std::string::npos) {
          bad(where + ": assimp reads a comment as an element, and this one as having '" + digits.substr(0, 24) +
              "' instances");
        }
      }
      continue;
    }
    if (key == "format") bad(where + ": a second format line");
    if (key == "element") {
      if (tok.size() != 3 || tok[2].empty() || tok[2].size() > 12 || !allDigits(tok[2])) {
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
      PlyElement element;
      element.name = tok[1];
      element.count = std::stoull(tok[2]);
      if (!assimpKnowsElement(element.name) && element.count > 0) {
        bad(where + ": assimp reads no instances of an element named '" + element.name.substr(0, 24) +
            "' (only vertex, face, tristrips, edge and material), so it would read their data as the next element's");
      }
      elements += element.count;
      header.elements.push_back(element);
      in_element = true;
    } else if (key == "property") {
      PlyProperty p;
      bool ok = in_element;
      if (ok && tok.size() == 3) {
        ok = plyTypeNamed(tok[1], &p.value_type);
      } else if (ok && tok.size() == 5 && tok[1] == "list") {
        p.is_list = true;
        ok = plyTypeNamed(tok[2], &p.count_type) && plyTypeNamed(tok[3], &p.value_type);
        if (ok && !isIntegerType(p.count_type)) bad(where + ": a list's count type must be an integer type");
      } else {
        ok = false;
      }
      if (!ok) {
        bad(where + ": expected 'property TYPE NAME' or 'property list TYPE TYPE NAME' right after an element "
                    "line or another property");
      }
      header.elements.back().properties.push_back(p);
    } else if (key == "end_header") {
      if (tok.size() != 1) bad(where + ": extra tokens after end_header");
      // The body starts after the first line-end byte (assimp's IOStreamBuffer consumes one;
      // after "\r\n" a binary body starts at the '\n', and its ASCII reader skips that '\n').
      header.body_offset = header.format == PlyFormat::kAscii || !crlf ? pos : pos - 1;
      header.body_first_line = line_no + 1;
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
  return header;
}

/// Every instance line of an ASCII body: printable, not blank, with a token of its property's
/// type for every value, and every list count a plain non-negative integer no larger than the
/// number of tokens after it on the line. Lines after the last instance are not read.
template <typename Bad>
void checkAsciiBody(std::istream& in, const PlyHeader& header, Bad bad) {
  int line_no = header.body_first_line - 1;
  std::string line;
  for (const PlyElement& element : header.elements) {
    for (std::uintmax_t k = 0; k < element.count; ++k) {
      const std::string where = "line " + std::to_string(line_no + 1) + " (" + element.name.substr(0, 24) + " " +
                                std::to_string(k) + ")";
      if (!std::getline(in, line)) bad("the body ends before " + where);
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      for (const char c : line) {
        if (!(c == '\t' || (c >= 32 && c < 127))) bad(where + " has a non-printable byte");
      }
      const std::vector<std::string> tok = splitOnBlanks(line);
      if (tok.empty()) bad(where + " is blank");
      std::size_t t = 0;
      const auto value = [&](PlyType type) {
        if (t >= tok.size()) bad(where + " has fewer values than its element's properties");
        const std::string& v = tok[t++];
        const bool ok = isIntegerType(type) ? isIntegerToken(v, isSignedType(type)) : isRealToken(v);
        if (!ok) {
          bad(where + ": '" + v.substr(0, 24) + "' is not " + (isIntegerType(type) ? "an integer" : "a number"));
        }
      };
      for (const PlyProperty& p : element.properties) {
        if (!p.is_list) {
          value(p.value_type);
          continue;
        }
        if (t >= tok.size()) bad(where + " has fewer values than its element's properties");
        const std::string& count = tok[t++];
        if (!allDigits(count) || count.size() > 10 || std::stoull(count) > tok.size() - t) {
          bad(where + ": the list count '" + count.substr(0, 24) + (count.size() > 24 ? "..." : "") +
              "' is not a count of the " + std::to_string(tok.size() - t) + " values after it");
        }
        for (std::uintmax_t n = std::stoull(count); n > 0; --n) value(p.value_type);
      }
    }
  }
}

/// Reads a file at increasing offsets through a 1 MB window (a seek per list count would re-read
/// a stream buffer per face).
class ForwardReader {
 public:
  explicit ForwardReader(std::istream& in) : in_(in), window_(std::size_t{1} << 20) {}
  /// The `n` (<= 8) bytes at `offset`, or null if the file ends first. Offsets never decrease.
  const unsigned char* at(std::uintmax_t offset, std::size_t n) {
    if (offset < begin_ || offset + n > begin_ + size_) {
      in_.clear();
      in_.seekg(static_cast<std::streamoff>(offset));
      in_.read(reinterpret_cast<char*>(window_.data()), static_cast<std::streamsize>(window_.size()));
      begin_ = offset;
      size_ = static_cast<std::size_t>(in_.gcount());
      if (n > size_) return nullptr;
    }
    return window_.data() + (offset - begin_);
  }

 private:
  std::istream& in_;
  std::vector<unsigned char> window_;
  std::uintmax_t begin_ = 0;
  std::size_t size_ = 0;
};

/// Every instance of a binary body inside the file, and every list count non-negative with its
/// values inside the file.
template <typename Bad>
void checkBinaryBody(std::istream& in, const PlyHeader& header, std::uintmax_t file_size, Bad bad) {
  ForwardReader reader(in);
  const bool big_endian = header.format == PlyFormat::kBinaryBigEndian;
  std::uintmax_t at = header.body_offset;
  const auto remaining = [&] { return at <= file_size ? file_size - at : 0; };
  const auto skip = [&](std::uintmax_t bytes, const std::string& what) {
    if (bytes > remaining()) bad(what + " at byte " + std::to_string(at) + " runs past the end of the file");
    at += bytes;
  };
  for (const PlyElement& element : header.elements) {
    std::uintmax_t fixed = 0;
    bool has_list = false;
    for (const PlyProperty& p : element.properties) {
      has_list = has_list || p.is_list;
      if (!p.is_list) fixed += byteSize(p.value_type);
    }
    if (!has_list) {  // every instance the same size: one bound for the element
      if (fixed > 0 && element.count > remaining() / fixed) {
        bad("the " + std::to_string(element.count) + " " + element.name.substr(0, 24) + " instances from byte " +
            std::to_string(at) + " run past the end of the file");
      }
      at += fixed * element.count;
      continue;
    }
    for (std::uintmax_t k = 0; k < element.count; ++k) {
      const std::string what = element.name.substr(0, 24) + " " + std::to_string(k);
      for (const PlyProperty& p : element.properties) {
        if (!p.is_list) {
          skip(byteSize(p.value_type), what);
          continue;
        }
        const std::size_t count_size = byteSize(p.count_type);
        if (count_size > remaining()) bad(what + "'s list count at byte " + std::to_string(at) + " is past the end of the file");
        const unsigned char* b = reader.at(at, count_size);
        if (b == nullptr) bad(what + "'s list count at byte " + std::to_string(at) + " cannot be read");
        std::uint32_t raw = 0;
        for (std::size_t i = 0; i < count_size; ++i) {
          const std::size_t byte = big_endian ? i : count_size - 1 - i;
          raw = raw << 8 | b[byte];
        }
        const bool negative = isSignedType(p.count_type) && (raw >> (8 * count_size - 1)) != 0;
        if (negative) bad(what + "'s list count at byte " + std::to_string(at) + " is negative");
        at += count_size;
        if (raw > remaining() / byteSize(p.value_type)) {
          bad(what + "'s list count " + std::to_string(raw) + " at byte " + std::to_string(at - count_size) +
              " does not fit in the " + std::to_string(remaining()) + " bytes after it");
        }
        at += static_cast<std::uintmax_t>(raw) * byteSize(p.value_type);
      }
    }
  }
}

}  // namespace

/// See mesh_input_guards.h. The header must be: "ply"; on line 2 "format ascii|binary_little_endian|
/// binary_big_endian 1.0"; then "element NAME COUNT" lines each directly followed by "property
/// TYPE NAME" or "property list INTTYPE TYPE NAME" lines, "comment" and "obj_info" lines between
/// those blocks (a comment must not start with a count), and "end_header", all printable ASCII. Element counts must fit in the file (one byte per element at least),
/// and only elements assimp knows may have instances. An ASCII body's instance lines must hold
/// a value of the right kind for every property, and each list count must count values on its
/// line; a binary body's instances and lists must lie inside the file.
void checkPly(const std::string& path, const std::string& head, std::uintmax_t file_size) {
  const PlyHeader header = parsePlyHeader(head, file_size, [&](const std::string& why) {
    throw InputError(path, kFileField, "malformed PLY header: " + why);
  });
  const auto bad = [&](const std::string& why) { throw InputError(path, kFileField, "malformed PLY body: " + why); };
  std::ifstream in(path, std::ios::binary);
  if (!in) bad("cannot be read again after its header");
  if (header.format == PlyFormat::kAscii) {
    in.seekg(static_cast<std::streamoff>(header.body_offset));
    checkAsciiBody(in, header, bad);
  } else {
    checkBinaryBody(in, header, file_size, bad);
  }
}

}  // namespace ezlift::meshes::detail
