#include "mesh/text_encoding.h"

#include <fmt/format.h>

#include <fstream>
#include <string>

#include "core/ascii_lower.h"
#include "mesh/mesh_import.h"

namespace deflect {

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
  if (!encoding) return;
  throw MeshImportError(fmt::format(
      "mesh file '{}' is {} text (it starts with a {} byte-order mark), which assimp does not read in this format; "
      "convert it to UTF-8 (for example: iconv -f {} -t UTF-8 IN > OUT, which drops the mark)",
      file.string(), encoding, encoding, std::string(encoding, 6)));
}

}  // namespace deflect
