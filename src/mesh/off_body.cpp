#include "mesh/off_body.h"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <string>
#include <vector>

#include "mesh/data_lines.h"
#include "mesh/mesh_import.h"

namespace deflect {
namespace {

[[noreturn]] void refuse_truncated(const std::filesystem::path& file, const std::string& what,
                                   unsigned long long lines) {
  throw MeshImportError(fmt::format("mesh file '{}' declares {} but holds only {} line{} of data (truncated)",
                                    file.string(), what, lines, lines == 1 ? "" : "s"));
}

}  // namespace

void check_off_body(const std::filesystem::path& file, std::uint64_t body, unsigned long long vertices,
                    unsigned long long faces, bool plain_vertices) {
  const unsigned long long wanted = vertices + faces;
  unsigned long long seen = 0;
  const auto refuse_line = [&](const char* what, unsigned long long number, const std::string& line) {
    throw MeshImportError(fmt::format("mesh file '{}': {} {} is not {} (it reads \"{}\")", file.string(),
                                      seen > vertices ? "face" : "vertex", number, what,
                                      line.size() > 60 ? line.substr(0, 60) + "..." : line));
  };
  const unsigned long long got = visit_data_lines(file, body, true, [&](const std::string& line, bool cut) {
    ++seen;
    if (cut) return seen < wanted;  // longer than is kept: counted, not read
    // Read with from_chars: this runs for every vertex and face.
    const char* p = line.data();
    const char* const end = p + line.size();
    const auto next = [&](auto& value) {
      while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
      const auto [stop, ec] = std::from_chars(p, end, value);
      if (ec != std::errc()) return false;
      p = stop;
      return true;
    };
    if (seen <= vertices) {
      double x = 0, y = 0, z = 0;
      if (plain_vertices && !(next(x) && next(y) && next(z))) refuse_line("three coordinates", seen, line);
      return seen < wanted;
    }
    // "n i_1 ... i_n [colour]"; assimp crashes on some lines that are not (found by fuzzing).
    const unsigned long long face = seen - vertices;
    long long n = 0;
    if (!next(n) || n < 1) refuse_line("a vertex count and that many vertex indices", face, line);
    for (long long i = 0; i < n; ++i) {
      long long index = 0;
      if (!next(index)) refuse_line("a vertex count and that many vertex indices", face, line);
      if (index < 0 || static_cast<unsigned long long>(index) >= vertices)
        throw stray_vertex_error(file, face, static_cast<double>(index), vertices);
    }
    return seen < wanted;
  });
  if (got < wanted) refuse_truncated(file, fmt::format("{} vertices and {} faces", vertices, faces), got);
}

}  // namespace deflect
