#include "mesh/obj_data.h"

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>

#include "core/ascii_lower.h"
#include "core/printable.h"
#include "mesh/mesh_import.h"

namespace deflect {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// Calls visit(number, line) for each line of `text`, lines ending in a
// backslash joined with the next (OBJ's continuation) and numbered by their first.
template <typename Visit>
void for_each_line(const std::string& text, Visit visit) {
  std::string joined;
  std::size_t number = 1, first = 1;
  for (std::size_t k = 0; k <= text.size();) {
    const std::size_t end = std::min(text.find('\n', k), text.size());
    std::string_view line(text.data() + k, end - k);
    while (!line.empty() && is_blank(line.back())) line.remove_suffix(1);
    if (!line.empty() && line.back() == '\\') {
      if (joined.empty()) first = number;
      joined.append(line.substr(0, line.size() - 1)).push_back(' ');
    } else if (!joined.empty()) {
      joined.append(line);
      visit(first, std::string_view(joined));
      joined.clear();
    } else {
      visit(number, line);
    }
    ++number;
    k = end + 1;
  }
  if (!joined.empty()) visit(first, std::string_view(joined));
}

// The first word of a line and the rest.
std::pair<std::string_view, std::string_view> split_keyword(std::string_view line) {
  std::size_t k = 0;
  while (k < line.size() && is_blank(line[k])) ++k;
  std::size_t e = k;
  while (e < line.size() && !is_blank(line[e])) ++e;
  return {line.substr(k, e - k), line.substr(e)};
}


}  // namespace

std::vector<std::filesystem::path> check_obj_data(const std::filesystem::path& file) {
  std::vector<std::filesystem::path> libraries;
  if (ascii_lower(file.extension().string()) != ".obj") return libraries;
  std::ifstream in(file, std::ios::binary);
  const std::string text(std::istreambuf_iterator<char>(in), {});
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw MeshImportError(fmt::format("mesh file '{}': line {}: {}", file.string(), line, what));
  };
  // Kinds of numbered line: v, vt, vn. First their totals, for indices that
  // name lines further down; then the faces, with the counts so far for
  // negative (relative) indices.
  constexpr std::array<std::string_view, 3> kKinds = {"v", "vt", "vn"};
  constexpr std::array<const char*, 3> kWhat = {"vertex", "texture coordinate", "normal"};
  std::array<long long, 3> total{}, so_far{};
  for_each_line(text, [&](std::size_t, std::string_view line) {
    const auto keyword = split_keyword(line).first;
    for (std::size_t k = 0; k < kKinds.size(); ++k)
      if (keyword == kKinds[k]) ++total[k];
  });
  for_each_line(text, [&](std::size_t number, std::string_view line) {
    const auto [keyword, rest] = split_keyword(line);
    for (std::size_t k = 0; k < kKinds.size(); ++k)
      if (keyword == kKinds[k]) ++so_far[k];
    if (keyword == "mtllib") {
      std::string_view names = rest;
      while (!names.empty() && is_blank(names.front())) names.remove_prefix(1);
      if (!names.empty()) libraries.push_back(file.parent_path() / std::string(names));
      for (std::string_view words = names; !words.empty();) {
        const auto [word, after] = split_keyword(words);
        if (word.empty()) break;
        if (word.size() != names.size()) libraries.push_back(file.parent_path() / std::string(word));
        words = after;
      }
    }
    if (keyword != "f") return;
    int corners = 0;
    std::size_t k = 0;
    while (k < rest.size()) {
      while (k < rest.size() && is_blank(rest[k])) ++k;
      const std::size_t start = k;
      while (k < rest.size() && !is_blank(rest[k])) ++k;
      if (k == start) break;
      const std::string_view corner = rest.substr(start, k - start);
      // assimp takes the words of a comment after the corners for corners ("OBJ: Invalid face index").
      if (corner[0] == '#')
        fail(number, "a comment after a face's corners, which assimp cannot read; put it on a line of its own");
      ++corners;
      // v, v/vt, v//vn, v/vt/vn: up to three indices, the first required.
      std::size_t field = 0, from = 0;
      for (; from <= corner.size() && field < 3; ++field) {
        const std::size_t slash = std::min(corner.find('/', from), corner.size());
        const std::string_view index = corner.substr(from, slash - from);
        from = slash + 1;
        if (index.empty() && field > 0) continue;  // no texture coordinate (v//vn), or none given
        long long value = 0;
        // A '+' before the digits is read as assimp reads it.
        const std::string_view digits = !index.empty() && index[0] == '+' ? index.substr(1) : index;
        const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
        if (ec != std::errc() || end != digits.data() + digits.size() || value == 0 || digits.empty())
          fail(number, fmt::format("face corner \"{}\" is not \"v\", \"v/vt\", \"v//vn\" or \"v/vt/vn\" with "
                                   "indices counted from 1 (or back from -1)",
                                   printable(corner, 40)));
        if (value > 0 && value > total[field])
          fail(number, fmt::format("face corner \"{}\" names {} {}, but the file has {} (\"{}\" lines)", printable(corner, 40),
                                   kWhat[field], value, total[field], kKinds[field]));
        if (value < 0 && -value > so_far[field])
          fail(number, fmt::format("face corner \"{}\" names {} {}, counted back, but only {} come before it "
                                   "(\"{}\" lines)",
                                   printable(corner, 40), kWhat[field], value, so_far[field], kKinds[field]));
      }
      if (from <= corner.size())
        fail(number, fmt::format("face corner \"{}\" has more than three indices", printable(corner, 40)));
    }
    if (corners == 0) fail(number, "a face without corners (\"f\" alone)");
  });
  return libraries;
}

MtlColors read_mtl_colors(const std::vector<std::filesystem::path>& libraries) {
  MtlColors out;
  for (const std::filesystem::path& library : libraries) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(library, ec)) continue;
    std::ifstream in(library, std::ios::binary);
    if (!in) continue;
    out.any_library = true;
    std::string line, current;
    while (std::getline(in, line)) {
      std::string_view rest = line;
      while (!rest.empty() && (rest.back() == '\r' || is_blank(rest.back()))) rest.remove_suffix(1);
      const auto [keyword, after] = split_keyword(rest);
      std::string_view value = after;
      while (!value.empty() && is_blank(value.front())) value.remove_prefix(1);
      // Any case, as assimp reads them ("kd", "NEWMTL").
      const std::string word = ascii_lower(std::string(keyword));
      if (word == "newmtl") current = std::string(value);
      else if (word == "kd" && !current.empty()) out.with_kd.insert(current);
    }
  }
  return out;
}

}  // namespace deflect
