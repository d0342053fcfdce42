#include "mesh/off_body.h"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <string>
#include <vector>

#include "mesh/mesh_import.h"

namespace deflect {
namespace {

// Calls visit(line) for the data lines of an ASCII file from byte `offset`
// on (lines holding more than blanks; with `comments`, not starting with '#'),
// until it returns false; returns how many it was given. Read in chunks, and
// only a line's first 4 KiB are kept: a broken file may be one endless line.
template <typename Visit>
unsigned long long visit_data_lines(const std::filesystem::path& file, std::uint64_t offset, bool comments,
                                    Visit&& visit) {
  std::ifstream in(file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset));
  constexpr std::size_t kKeep = 4096;
  std::vector<char> chunk(std::size_t{1} << 20);
  std::string line;
  unsigned long long n = 0;
  bool more = true;
  const auto end_line = [&] {
    const auto first = line.find_first_not_of(" \t\r");
    if (first != std::string::npos && !(comments && line[first] == '#')) {
      ++n;
      more = visit(line);
    }
    line.clear();
  };
  while (more && in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    for (std::size_t i = 0; i < got && more; ++i) {
      if (chunk[i] == '\n') end_line();
      else if (line.size() < kKeep) line.push_back(chunk[i]);
    }
  }
  if (more && !line.empty()) end_line();
  return n;
}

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
  const unsigned long long got = visit_data_lines(file, body, true, [&](const std::string& line) {
    ++seen;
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
