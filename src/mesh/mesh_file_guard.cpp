#include "mesh/mesh_file_guard.h"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "mesh/mesh_import.h"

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
// Each vertex needs at least "0 0 0\n" (6 bytes), each face at least 2.
void check_off(const std::filesystem::path& file, const std::string& start, std::uintmax_t size) {
  std::istringstream in(start);
  std::vector<std::string> tokens;
  std::string line;
  while (tokens.size() < 4 && std::getline(in, line)) {
    std::istringstream words(line.substr(0, line.find('#')));
    for (std::string w; words >> w;) tokens.push_back(w);
  }
  if (tokens.empty() || tokens[0].size() < 3 || tokens[0].compare(tokens[0].size() - 3, 3, "OFF") != 0) return;
  std::size_t k = tokens[0].find('n') != std::string::npos ? 2 : 1;  // nOFF: skip the dimension
  if (tokens.size() < k + 2 || tokens[k] == "BINARY") return;
  bool overflow_v = false, overflow_f = false;
  const auto vertices = parse_count(tokens[k], overflow_v), faces = parse_count(tokens[k + 1], overflow_f);
  if (overflow_v || (vertices && *vertices > size / 6)) refuse(file, tokens[k] + " vertices", size);
  if (overflow_f || (faces && *faces > size / 2)) refuse(file, tokens[k + 1] + " faces", size);
}

// PLY: "element NAME COUNT" followed by its properties; an element takes at
// least its scalar sizes (binary) or two bytes per property (ASCII).
void check_ply(const std::filesystem::path& file, const std::string& start, std::uintmax_t size) {
  static const std::map<std::string, unsigned> kSizes = {
      {"char", 1},  {"uchar", 1}, {"int8", 1},    {"uint8", 1},   {"short", 2},   {"ushort", 2},
      {"int16", 2}, {"uint16", 2}, {"int", 4},    {"uint", 4},    {"int32", 4},   {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  if (start.rfind("ply", 0) != 0) return;
  std::istringstream in(start);
  std::string line;
  bool ascii = true;
  struct Element {
    std::string name, count;
    unsigned long long min_bytes = 0;
  };
  std::vector<Element> elements;
  bool ended = false;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "end_header") {
      ended = true;
      break;
    }
    if (word == "format") {
      std::string f;
      words >> f;
      ascii = f == "ascii";
    } else if (word == "element") {
      Element e;
      words >> e.name >> e.count;
      elements.push_back(e);
    } else if (word == "property" && !elements.empty()) {
      std::string type;
      words >> type;
      if (type == "list") words >> type;  // the count's type: a list takes at least its count
      const auto it = kSizes.find(type);
      elements.back().min_bytes += ascii ? 2 : (it != kSizes.end() ? it->second : 1);
    }
  }
  // Assimp's PLY reader never returns from a header without its end (found
  // by fuzzing: "end\xff\xff..._header" hung it), so that is refused here.
  if (!ended)
    throw MeshImportError(fmt::format("mesh file '{}' is a PLY file whose header has no \"end_header\" line in its "
                                      "first {} KiB (a broken header)",
                                      file.string(), kHeaderBytes >> 10));
  unsigned long long needed = 0;
  for (const Element& e : elements) {
    bool overflow = false;
    const auto count = parse_count(e.count, overflow);
    if (overflow || (count && e.min_bytes > 0 && *count > size / e.min_bytes))
      refuse(file, fmt::format("{} {} elements", e.count, e.name), size);
    if (count) needed += *count * e.min_bytes;
    if (needed > size) refuse(file, fmt::format("{} {} elements", e.count, e.name), size);
  }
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
