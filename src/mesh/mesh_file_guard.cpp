#include "mesh/mesh_file_guard.h"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

#include "mesh/mesh_import.h"
#include "mesh/ply_body.h"

namespace deflect {
namespace {

// Headers are short; a few kilobytes hold any real one.
constexpr std::size_t kHeaderBytes = 1 << 16;

std::string read_start(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string text(kHeaderBytes, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

// A count as written; nullopt when it is not a plain non-negative integer
// (or overflows, which is as impossible as a count gets).
std::optional<unsigned long long> parse_count(const std::string& token, bool& overflow) {
  unsigned long long value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  overflow = ec == std::errc::result_out_of_range;
  if (ec != std::errc() || end != token.data() + token.size()) return std::nullopt;
  return value;
}

[[noreturn]] void refuse(const std::filesystem::path& file, const std::string& what, std::uintmax_t size) {
  throw MeshImportError(fmt::format("mesh file '{}' declares {} but is only {} bytes long (a broken header)",
                                    file.string(), what, size));
}

// Calls visit(line) for the data lines of an ASCII file from byte `offset`
// on (lines holding more than blanks; with `comments`, not starting with '#'),
// until it returns false; returns how many it was given. Read in chunks, and
// only a line's first 4 KiB are kept: a broken file may be one endless line.
template <typename Visit>
unsigned long long visit_data_lines(const std::filesystem::path& file, std::size_t offset, bool comments,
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

// OFF: [ST][C][N][4][n]OFF, for nOFF a dimension, then "vertices faces edges".
// Each vertex needs at least "0 0 0\n" (6 bytes), each face at least 2. In
// ASCII, each vertex and face is a line, and every line the counts promise
// must be there: assimp makes up the missing ones. A face's indices must name
// vertices of the file: assimp clamps them into range instead.
void check_off(const std::filesystem::path& file, const std::string& start, std::uintmax_t size) {
  std::vector<std::string> tokens;
  std::size_t body = 0;  // where the line after the counts starts
  std::size_t k = 1;     // the token holding the vertex count
  while (body < start.size()) {
    const std::size_t end = std::min(start.find('\n', body), start.size());
    const std::string line = start.substr(body, end - body);
    std::istringstream words(line.substr(0, line.find('#')));
    for (std::string w; words >> w;) tokens.push_back(w);
    body = end + 1;
    if (!tokens.empty()) {
      if (tokens[0].size() < 3 || tokens[0].compare(tokens[0].size() - 3, 3, "OFF") != 0) return;
      k = tokens[0].find('n') != std::string::npos ? 2 : 1;  // nOFF: skip the dimension
      if (tokens.size() > k && tokens[k] == "BINARY") return;
      if (tokens.size() >= k + 2) break;
    }
  }
  if (tokens.size() < k + 2) return;
  bool overflow_v = false, overflow_f = false;
  const auto vertices = parse_count(tokens[k], overflow_v), faces = parse_count(tokens[k + 1], overflow_f);
  if (overflow_v || (vertices && *vertices > size / 6)) refuse(file, tokens[k] + " vertices", size);
  if (overflow_f || (faces && *faces > size / 2)) refuse(file, tokens[k + 1] + " faces", size);
  if (!vertices || !faces || body > start.size()) return;
  const unsigned long long wanted = *vertices + *faces;
  const bool plain_vertices = k == 1;  // x y z [...]; nOFF's have its dimension
  unsigned long long seen = 0;
  const auto refuse_line = [&](const char* what, unsigned long long number, const std::string& line) {
    throw MeshImportError(fmt::format("mesh file '{}': {} {} is not {} (it reads \"{}\")", file.string(),
                                      seen > *vertices ? "face" : "vertex", number, what,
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
    if (seen <= *vertices) {
      double x = 0, y = 0, z = 0;
      if (plain_vertices && !(next(x) && next(y) && next(z))) refuse_line("three coordinates", seen, line);
      return seen < wanted;
    }
    // "n i_1 ... i_n [colour]"; assimp crashes on some lines that are not (found by fuzzing).
    const unsigned long long face = seen - *vertices;
    long long n = 0;
    if (!next(n) || n < 1) refuse_line("a vertex count and that many vertex indices", face, line);
    for (long long i = 0; i < n; ++i) {
      long long index = 0;
      if (!next(index)) refuse_line("a vertex count and that many vertex indices", face, line);
      if (index < 0 || static_cast<unsigned long long>(index) >= *vertices)
        throw MeshImportError(fmt::format("mesh file '{}': face {} refers to vertex {}, but the file has {} "
                                          "vertices (0 to {})",
                                          file.string(), face, index, *vertices, *vertices - 1));
    }
    return seen < wanted;
  });
  if (got < wanted) refuse_truncated(file, fmt::format("{} vertices and {} faces", *vertices, *faces), got);
}

// PLY: "element NAME COUNT" followed by its properties; an element takes at
// least its scalar sizes (binary) or two bytes per property (ASCII). Then the
// data are walked against the header (ply_body.h).
void check_ply(const std::filesystem::path& file, const std::string& start, std::uintmax_t size) {
  if (start.rfind("ply", 0) != 0) return;
  std::istringstream in(start);
  std::string line;
  std::optional<PlyFormat> format;
  struct Element {
    std::string name, count;
    unsigned long long min_bytes = 0;
    std::vector<PlyProperty> properties;
  };
  std::vector<Element> elements;
  bool ended = false;
  std::size_t body = 0;  // where the data start
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "end_header") {
      ended = true;
      body = static_cast<std::size_t>(in.tellg());  // in is good: it just read this line
      break;
    }
    if (word == "format") {
      std::string f;
      words >> f;
      if (f == "ascii") format = PlyFormat::Ascii;
      if (f == "binary_little_endian") format = PlyFormat::BinaryLittleEndian;
      if (f == "binary_big_endian") format = PlyFormat::BinaryBigEndian;
    } else if (word == "element") {
      Element e;
      words >> e.name >> e.count;
      elements.push_back(e);
    } else if (word == "property" && !elements.empty()) {
      PlyProperty p;
      std::string type;
      words >> type;
      if (type == "list") {
        p.list = true;
        words >> type;  // the count's type: a list takes at least its count
        p.count_type = PlyType::named(type);
        std::string item;
        words >> item;
        p.type = PlyType::named(item);
      } else {
        p.type = PlyType::named(type);
      }
      words >> p.name;
      const unsigned bytes = p.list ? p.count_type.bytes : p.type.bytes;
      elements.back().min_bytes += format == PlyFormat::Ascii ? 2 : (bytes > 0 ? bytes : 1);
      elements.back().properties.push_back(p);
    }
  }
  // Assimp's PLY reader never returns from a header without its end (found
  // by fuzzing: "end\xff\xff..._header" hung it), so that is refused here.
  if (!ended)
    throw MeshImportError(fmt::format("mesh file '{}' is a PLY file whose header has no \"end_header\" line in its "
                                      "first {} KiB (a broken header)",
                                      file.string(), kHeaderBytes >> 10));
  unsigned long long needed = 0;
  std::vector<PlyElement> declared;
  bool counted = true;
  for (const Element& e : elements) {
    bool overflow = false;
    const auto count = parse_count(e.count, overflow);
    if (overflow || (count && e.min_bytes > 0 && *count > size / e.min_bytes))
      refuse(file, fmt::format("{} {} elements", e.count, e.name), size);
    if (count) needed += *count * e.min_bytes;
    if (needed > size) refuse(file, fmt::format("{} {} elements", e.count, e.name), size);
    if (count) declared.push_back({e.name, *count, e.properties});
    else counted = false;
  }
  if (format && counted) check_ply_body(file, body, *format, declared);  // else assimp will say what is wrong
}

}  // namespace

void check_declared_counts(const std::filesystem::path& file) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) return;  // assimp will say what is wrong
  // By content, not by name: assimp recognises these formats by their first bytes too.
  const std::string start = read_start(file);
  check_off(file, start, size);
  check_ply(file, start, size);
}

}  // namespace deflect
