#include "mesh/mesh_size_estimate.h"

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "core/ascii_lower.h"
#include "mesh/mesh_file_guard.h"

namespace deflect {

namespace {

// OBJ: lines starting "f " (one triangle at least each) and "v ", counted a
// buffer at a time; a line split between buffers is counted by its start.
void count_obj_lines(std::ifstream& in, MeshSizeEstimate& out) {
  std::vector<char> buffer(1 << 20);
  bool line_start = true;
  char first = 0;  // a line's first byte, when the buffer ended right after it
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    for (std::size_t k = 0; k < n; ++k) {
      const char c = buffer[k];
      if (first != 0) {
        if (c == ' ' || c == '\t') (first == 'f' ? out.triangles : out.vertices) += 1;
        first = 0;
      }
      if (line_start && (c == 'f' || c == 'v')) first = c;
      line_start = c == '\n';
    }
  }
}

}  // namespace

MeshSizeEstimate estimate_mesh_size(const std::filesystem::path& file) {
  MeshSizeEstimate out;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) return out;
  out.file_bytes = size;
  std::ifstream in(file, std::ios::binary);
  if (!in) return out;
  char head[84] = {};
  in.read(head, sizeof head);
  const bool whole_head = in.gcount() == sizeof head;
  const std::string ext = ascii_lower(file.extension().string());
  std::uint32_t stl_count = 0;
  std::memcpy(&stl_count, head + 80, 4);  // little-endian, as x86 is
  // A binary STL is 84 bytes and 50 a triangle (its 80-byte header may begin with "solid" too).
  if (ext == ".stl" && whole_head && size == 84 + 50 * static_cast<std::uint64_t>(stl_count)) {
    out.triangles = stl_count;
    out.vertices = out.triangles / 2;  // a closed mesh's, once corners are joined
  } else if (ext == ".obj") {
    in.clear();
    in.seekg(0);
    count_obj_lines(in, out);
  } else if (const DeclaredCounts declared = declared_counts(file); declared.faces + declared.vertices > 0) {
    out.triangles = declared.faces;  // PLY, OFF: counts the file can hold (impossible ones are refused)
    out.vertices = declared.vertices;
  }
  return out;
}

}  // namespace deflect
