#include "mesh/mesh_size_estimate.h"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/ascii_lower.h"

namespace deflect {

namespace {

std::uint64_t number_at(std::string_view text, std::size_t at) {
  while (at < text.size() && (text[at] == ' ' || text[at] == '\t')) ++at;
  std::uint64_t n = 0;
  std::from_chars(text.data() + at, text.data() + text.size(), n);
  return n;
}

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

// PLY: "element vertex N" and "element face N" in the header.
void read_ply_header(std::string_view head, MeshSizeEstimate& out) {
  for (std::size_t k = 0; k < head.size();) {
    const std::size_t end = std::min(head.find('\n', k), head.size());
    const std::string_view line = head.substr(k, end - k);
    if (line.rfind("element vertex ", 0) == 0) out.vertices = number_at(line, 15);
    if (line.rfind("element face ", 0) == 0) out.triangles = number_at(line, 13);
    if (line.rfind("end_header", 0) == 0) break;
    k = end + 1;
  }
}

// OFF: "OFF" (maybe with a prefix such as C or N), then "V F E", comments skipped.
void read_off_header(std::string_view head, MeshSizeEstimate& out) {
  std::size_t k = head.find('\n');
  while (k != std::string_view::npos && k + 1 < head.size()) {
    const std::size_t end = std::min(head.find('\n', k + 1), head.size());
    std::string_view line = head.substr(k + 1, end - k - 1);
    const std::size_t first = line.find_first_not_of(" \t\r");
    k = end < head.size() ? end : std::string_view::npos;
    if (first == std::string_view::npos || line[first] == '#') continue;
    line = line.substr(first);
    std::uint64_t v = 0, f = 0;
    auto r = std::from_chars(line.data(), line.data() + line.size(), v);
    if (r.ec != std::errc{}) return;
    while (r.ptr < line.data() + line.size() && (*r.ptr == ' ' || *r.ptr == '\t')) ++r.ptr;
    if (std::from_chars(r.ptr, line.data() + line.size(), f).ec != std::errc{}) return;
    out.vertices = v, out.triangles = f;
    return;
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
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  const std::string ext = ascii_lower(file.extension().string());
  std::uint32_t stl_count = 0;
  if (head.size() >= 84) std::memcpy(&stl_count, head.data() + 80, 4);  // little-endian, as x86 is
  // A binary STL is 84 bytes and 50 a triangle (its 80-byte header may begin with "solid" too).
  if (ext == ".stl" && head.size() >= 84 && size == 84 + 50 * static_cast<std::uint64_t>(stl_count)) {
    out.triangles = stl_count;
    out.vertices = out.triangles / 2;  // a closed mesh's, once corners are joined
  } else if (head.rfind("ply", 0) == 0) {
    read_ply_header(head, out);
  } else if (head.find("OFF") != std::string::npos && head.find("OFF") < 4) {
    read_off_header(head, out);
  } else if (ext == ".obj") {
    in.clear();
    in.seekg(0);
    count_obj_lines(in, out);
  }
  // A header's counts only as far as the file could hold them (3 bytes an
  // element at the least): an impossible count is refused with its own
  // message once the file is checked against its header (mesh_file_guard.h).
  out.triangles = std::min(out.triangles, size / 3);
  out.vertices = std::min(out.vertices, size / 3);
  return out;
}

}  // namespace deflect
