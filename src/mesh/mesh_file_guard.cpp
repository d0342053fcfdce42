#include "mesh/mesh_file_guard.h"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "core/printable.h"
#include "mesh/mesh_import.h"
#include "mesh/off_body.h"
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

// OFF: [ST][C][N][4][n]OFF, for nOFF a dimension, then "vertices faces edges".
// Each vertex needs at least "0 0 0\n" (6 bytes), each face at least 2. Then
// the data of ASCII files are walked against the counts (off_body.h).
DeclaredCounts check_off(const std::filesystem::path& file, const std::string& start, std::uintmax_t size,
                         bool walk_data) {
  std::vector<std::string> tokens;
  std::vector<std::size_t> line_of;  // the line each token is on
  std::size_t body = 0;  // where the line after the counts starts
  std::size_t k = 1;     // the token holding the vertex count
  for (std::size_t number = 1; body < start.size(); ++number) {
    const std::size_t end = std::min(start.find('\n', body), start.size());
    const std::string line = start.substr(body, end - body);
    std::istringstream words(line.substr(0, line.find('#')));
    for (std::string w; words >> w;) tokens.push_back(w), line_of.push_back(number);
    body = end + 1;
    if (!tokens.empty()) {
      if (tokens[0].size() < 3 || tokens[0].compare(tokens[0].size() - 3, 3, "OFF") != 0) return {};
      k = tokens[0].find('n') != std::string::npos ? 2 : 1;  // nOFF: skip the dimension
      if (tokens.size() > k && tokens[k] == "BINARY") return {};
      if (tokens.size() >= k + 2) break;
    }
  }
  if (tokens.size() < k + 2) return {};
  bool overflow_v = false, overflow_f = false;
  const auto vertices = parse_count(tokens[k], overflow_v), faces = parse_count(tokens[k + 1], overflow_f);
  // assimp reads the counts from one line and, when they are not counts,
  // reads on regardless: the mesh fuzzer found a counts line of "8" alone
  // that crashed it (SEGV).
  if (line_of[k] != line_of[k + 1] || (!vertices && !overflow_v) || (!faces && !overflow_f)) {
    std::string counts;
    for (std::size_t t = k; t < tokens.size() && line_of[t] == line_of[k]; ++t) counts += (t > k ? " " : "") + tokens[t];
    throw MeshImportError(fmt::format("mesh file '{}': line {} is not the OFF counts line \"vertices faces edges\" "
                                      "(it reads \"{}\")",
                                      file.string(), line_of[k], printable(counts)));
  }
  if (overflow_v || (vertices && *vertices > size / 6)) refuse(file, tokens[k] + " vertices", size);
  if (overflow_f || (faces && *faces > size / 2)) refuse(file, tokens[k + 1] + " faces", size);
  if (!vertices || !faces) return {};
  if (walk_data && body <= start.size()) check_off_body(file, body, *vertices, *faces, k == 1);
  return {*vertices, *faces};
}

// PLY: "element NAME COUNT" followed by its properties; an element takes at
// least its scalar sizes (binary) or two bytes per property (ASCII). Then the
// data are walked against the header (ply_body.h).
DeclaredCounts check_ply(const std::filesystem::path& file, const std::string& start, std::uintmax_t size,
                         bool walk_data) {
  if (start.rfind("ply", 0) != 0) return {};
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
      else if (f == "binary_little_endian") format = PlyFormat::BinaryLittleEndian;
      else if (f == "binary_big_endian") format = PlyFormat::BinaryBigEndian;
      else  // assimp said "Validation failed: aiMesh::mFaces[0]::mIndices[0] is out of range"
        throw MeshImportError(fmt::format("mesh file '{}' is a PLY file of format \"{}\", which PLY does not have "
                                          "(ascii, binary_little_endian or binary_big_endian)",
                                          file.string(), f));
    } else if (word == "element") {
      Element e;
      words >> e.name >> e.count;
      // assimp 5.2.5 reads a second element of one name into the first one's
      // arrays (two vertex elements: a heap overflow, then a bad free; found
      // by the mesh fuzzer).
      for (const Element& before : elements)
        if (before.name == e.name)
          throw MeshImportError(fmt::format("mesh file '{}' is a PLY file whose header declares element \"{}\" twice",
                                            file.string(), e.name));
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
      // Types PLY does not have: assimp said "Vertices should be declared before faces".
      for (const PlyType* t : {&p.type, p.list ? &p.count_type : &p.type})
        if (t->bytes == 0)
          throw MeshImportError(fmt::format("mesh file '{}' is a PLY file whose property \"{}\" of element \"{}\" has "
                                            "a type PLY does not have (it reads \"{}\")",
                                            file.string(), p.name, elements.back().name, printable(line)));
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
  DeclaredCounts counts;
  for (const Element& e : elements) {
    bool overflow = false;
    const auto count = parse_count(e.count, overflow);
    if (!count && !overflow)  // assimp said "Vertices should be declared before faces"
      throw MeshImportError(fmt::format("mesh file '{}' is a PLY file whose element \"{}\" has a count of \"{}\", "
                                        "which is not a whole number",
                                        file.string(), e.name, e.count));
    if (overflow || (count && e.min_bytes > 0 && *count > size / e.min_bytes))
      refuse(file, fmt::format("{} {} elements", e.count, e.name), size);
    if (count) needed += *count * e.min_bytes;
    if (needed > size) refuse(file, fmt::format("{} {} elements", e.count, e.name), size);
    // assimp 5.2 reads each strip of a "tristrips" element as its last
    // triangle only, without a word: refused rather than shown with holes.
    if (count && *count > 0 && e.name == "tristrips")
      throw MeshImportError(fmt::format("mesh file '{}' is a PLY file of triangle strips (element \"tristrips\"), which "
                                        "its reader cannot take whole; save it with faces instead (element \"face\")",
                                        file.string()));
    if (count) declared.push_back({e.name, *count, e.properties});
    else counted = false;
    if (count && e.name == "vertex") counts.vertices = *count;
    if (count && e.name == "face") counts.faces = *count;
  }
  // Else assimp will say what is wrong.
  if (walk_data && format && counted) check_ply_body(file, body, *format, declared);
  return counts;
}

DeclaredCounts check_counts(const std::filesystem::path& file, bool walk_data) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) return {};  // assimp will say what is wrong
  // By content, not by name: assimp recognises these formats by their first bytes too.
  const std::string start = read_start(file);
  const DeclaredCounts off = check_off(file, start, size, walk_data);
  const DeclaredCounts ply = check_ply(file, start, size, walk_data);
  return off.vertices + off.faces > 0 ? off : ply;
}

}  // namespace

void check_declared_counts(const std::filesystem::path& file) { check_counts(file, true); }

DeclaredCounts declared_counts(const std::filesystem::path& file) { return check_counts(file, false); }

}  // namespace deflect
