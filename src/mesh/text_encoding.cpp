#include "mesh/text_encoding.h"

#include <fmt/format.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "core/ascii_lower.h"
#include "mesh/mesh_import.h"

namespace deflect {

namespace {

// A UTF-8 byte-order mark: assimp's PLY reader refuses the file ("Incorrect
// magic number"), and its OBJ reader takes the mark for part of the first
// statement's keyword and skips that statement: "v 0 0 0" went missing and
// every face shifted to the wrong corners, without a word. Harmless before a
// comment or a blank line (a common first line), so only then let through.
void check_utf8_mark(const std::filesystem::path& file, const std::string& ext, std::ifstream& in) {
  if (ext != ".obj" && ext != ".ply") return;  // the other readers skip the mark
  if (ext == ".obj") {
    in.clear();
    in.seekg(3);
    std::string first;
    std::getline(in, first);
    const auto start = first.find_first_not_of(" \t\r");
    if (start == std::string::npos || first[start] == '#') return;
  }
  throw MeshImportError(fmt::format(
      "mesh file '{}' starts with a UTF-8 byte-order mark, which assimp's {} reader {}; remove the mark "
      "(for example: sed -i '1s/^\\xEF\\xBB\\xBF//' FILE)",
      file.string(), ext == ".obj" ? "OBJ" : "PLY",
      ext == ".obj" ? "reads as part of the first statement, which it then drops" : "does not accept"));
}

}  // namespace

void check_text_encoding(const std::filesystem::path& file) {
  const std::string ext = ascii_lower(file.extension().string());
  if (ext != ".obj" && ext != ".ply" && ext != ".off" && ext != ".stl" && ext != ".dae" && ext != ".gltf") return;
  std::ifstream in(file, std::ios::binary);
  unsigned char bom[4] = {};
  in.read(reinterpret_cast<char*>(bom), 4);
  const auto got = in.gcount();
  const char* encoding = nullptr;
  // UTF-32 first: its little-endian mark starts with UTF-16's.
  if (got >= 4 && bom[0] == 0xFF && bom[1] == 0xFE && bom[2] == 0 && bom[3] == 0) encoding = "UTF-32LE";
  else if (got >= 4 && bom[0] == 0 && bom[1] == 0 && bom[2] == 0xFE && bom[3] == 0xFF) encoding = "UTF-32BE";
  else if (got >= 2 && bom[0] == 0xFF && bom[1] == 0xFE) encoding = "UTF-16LE";
  else if (got >= 2 && bom[0] == 0xFE && bom[1] == 0xFF) encoding = "UTF-16BE";
  if (got >= 3 && bom[0] == 0xEF && bom[1] == 0xBB && bom[2] == 0xBF) return check_utf8_mark(file, ext, in);
  if (!encoding) return;
  // A binary STL's 80-byte header is free-form: one whose size fits its
  // triangle count (84 + 50 n bytes) is not text, whatever its first bytes.
  if (ext == ".stl") {
    unsigned char rest[80] = {};
    in.read(reinterpret_cast<char*>(rest), 80);  // bytes 4 to 83: the count is at 80
    std::error_code ec;
    const auto size = std::filesystem::file_size(file, ec);
    if (!ec && in.gcount() == 80) {
      const std::uintmax_t count = rest[76] | rest[77] << 8 | rest[78] << 16 | std::uintmax_t{rest[79]} << 24;
      if (size == 84 + 50 * count) return;
    }
  }
  throw MeshImportError(fmt::format(
      "mesh file '{}' is {} text (it starts with a {} byte-order mark), which assimp does not read in this format; "
      "convert it to UTF-8 (for example: iconv -f {} -t UTF-8 IN > OUT, which drops the mark)",
      file.string(), encoding, encoding, std::string(encoding, 6)));
}

}  // namespace deflect
