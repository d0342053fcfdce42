#include "mesh/collada_data.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/printable.h"
#include "mesh/large_stack.h"
#include "mesh/mesh_import.h"

namespace deflect {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// The words of an element's text, each with its offset in the file.
template <typename Visit>
void for_each_word(std::string_view text, std::size_t at, Visit visit) {
  std::size_t k = 0;
  while (k < text.size()) {
    while (k < text.size() && is_space(text[k])) ++k;
    const std::size_t start = k;
    while (k < text.size() && !is_space(text[k])) ++k;
    if (k > start) visit(text.substr(start, k - start), at + start);
  }
}

// The value of attribute `name` in a tag's attribute text, if present.
std::optional<std::string> attribute(std::string_view attributes, std::string_view name) {
  for (std::size_t k = attributes.find(name); k != std::string_view::npos; k = attributes.find(name, k + 1)) {
    if (k > 0 && !is_space(attributes[k - 1])) continue;  // the end of another attribute's name
    std::size_t e = k + name.size();
    while (e < attributes.size() && is_space(attributes[e])) ++e;
    if (e >= attributes.size() || attributes[e] != '=') continue;
    ++e;
    while (e < attributes.size() && is_space(attributes[e])) ++e;
    if (e >= attributes.size() || (attributes[e] != '"' && attributes[e] != '\'')) return std::nullopt;
    const std::size_t close = attributes.find(attributes[e], e + 1);
    if (close == std::string_view::npos) return std::nullopt;
    return std::string(attributes.substr(e + 1, close - e - 1));
  }
  return std::nullopt;
}

// A whole number as assimp reads one: an optional '+', digits, and blanks
// around (in an attribute).
std::optional<unsigned long long> whole_number(std::string_view word) {
  while (!word.empty() && is_space(word.front())) word.remove_prefix(1);
  while (!word.empty() && is_space(word.back())) word.remove_suffix(1);
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  unsigned long long value = 0;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (ec != std::errc() || end != word.data() + word.size()) return std::nullopt;
  return value;
}

// assimp reads a decimal comma as a point (files exported in some locales have them: teapots.DAE).
bool is_number(std::string_view word) {
  std::string w(word);
  std::replace(w.begin(), w.end(), ',', '.');
  char* end = nullptr;
  (void)std::strtod(w.c_str(), &end);
  return end == w.c_str() + w.size();
}


struct Accessor {
  std::string source;  // the array's id, without '#'
  unsigned long long count = 0, stride = 1, offset = 0, params = 0;
  std::size_t at = 0;
};

struct IndexWord {
  unsigned long long value;
  std::size_t at;
  std::string element;
};

class ColladaCheck {
 public:
  ColladaCheck(const std::filesystem::path& file, std::string text) : file_(file), text_(std::move(text)) {}

  void run() {
    std::map<std::string, unsigned long long> array_size;  // float_array id -> numbers it holds
    std::vector<Accessor> accessors;
    // Of the indices, only how many and the largest: a file may hold hundreds of millions.
    unsigned long long index_count = 0;
    IndexWord top{0, 0, ""};
    std::vector<IndexWord> counts;
    bool references = false;  // a list was left unread
    std::size_t depth = 0;    // of the elements open at k
    for (std::size_t k = text_.find('<'); k != std::string::npos; k = text_.find('<', k + 1)) {
      if (text_.compare(k, 4, "<!--") == 0) {
        k = text_.find("-->", k);
        if (k == std::string::npos) break;
        continue;
      }
      if (text_.compare(k, 9, "<![CDATA[") == 0) {
        k = text_.find("]]>", k);
        if (k == std::string::npos) break;
        continue;
      }
      const std::size_t close = text_.find('>', k);
      if (close == std::string::npos) break;
      std::string_view tag(text_.data() + k + 1, close - k - 1);
      if (!tag.empty() && tag[0] == '/') depth -= depth > 0 ? 1 : 0;
      if (tag.empty() || tag[0] == '/' || tag[0] == '?' || tag[0] == '!') continue;
      // assimp reads elements recursively (large_stack.h): no real file nests this deep.
      if (tag.back() != '/' && ++depth > kMaxMeshFileDepth)
        fail(k, fmt::format("its elements nest more than {} deep", kMaxMeshFileDepth));
      std::size_t name_end = 0;
      while (name_end < tag.size() && !is_space(tag[name_end]) && tag[name_end] != '/') ++name_end;
      std::string_view name = tag.substr(0, name_end);
      if (const std::size_t colon = name.find(':'); colon != std::string_view::npos) name = name.substr(colon + 1);
      const std::string_view attributes = tag.substr(name_end);
      const bool empty_element = tag.back() == '/';
      const std::size_t body = close + 1;
      const std::size_t body_end = empty_element ? body : std::min(text_.find('<', body), text_.size());
      const std::string_view content(text_.data() + body, body_end - body);

      // Character references (&#32;), or markup inside (a comment, CDATA): the
      // list's words are not plain text up to its end tag; left to assimp.
      const bool list = name == "p" || name == "vcount" || name == "v" || name == "h" || name == "float_array";
      if (list && !empty_element &&
          (content.find('&') != std::string_view::npos || text_.compare(body_end, 2, "</") != 0)) {
        references = true;
        continue;
      }
      if (name == "p" || name == "vcount" || name == "v" || name == "h") {
        for_each_word(content, body, [&](std::string_view w, std::size_t at) {
          // In a skin's <vertex_weights>, joint -1 is the bind shape.
          if (name == "v" && w == "-1") return;
          const auto value = whole_number(w);
          if (!value)
            fail(at, fmt::format("<{}> holds \"{}\", which is not an index (a whole number, 0 or more)", name, printable(w, 40)));
          if (name == "vcount") counts.push_back({*value, at, "vcount"});  // corners of a polygon
          else {
            ++index_count;
            if (*value >= top.value) top = {*value, at, std::string(name)};
          }
        });
      } else if (name == "float_array") {
        unsigned long long held = 0;
        for_each_word(content, body, [&](std::string_view w, std::size_t at) {
          if (!is_number(w)) fail(at, fmt::format("<float_array> holds \"{}\", which is not a number", printable(w, 40)));
          ++held;
        });
        // assimp needs the count (without it, it crashed).
        const auto count = attribute(attributes, "count");
        if (!count) fail(k, fmt::format("<float_array{}> has no count attribute", id_text(attributes)));
        const auto declared = whole_number(*count);
        if (!declared) fail(k, fmt::format("<float_array> has a count of \"{}\", which is not a whole number", printable(*count, 40)));
        if (*declared != held)
          fail(k, fmt::format("<float_array{}> declares {} numbers but holds {}", id_text(attributes), *declared, held));
        if (const auto id = attribute(attributes, "id")) array_size[*id] = held;
      } else if (name == "accessor") {
        Accessor a;
        a.at = k;
        a.source = attribute(attributes, "source").value_or("");
        if (!a.source.empty() && a.source[0] == '#') a.source.erase(0, 1);
        for (auto [key, field] : {std::pair{"count", &a.count}, {"stride", &a.stride}, {"offset", &a.offset}})
          if (const auto value = attribute(attributes, key)) {
            const auto n = whole_number(*value);
            if (!n) fail(k, fmt::format("<accessor> has a {} of \"{}\", which is not a whole number", key, printable(*value, 40)));
            *field = *n;
          }
        // How many numbers an element takes: its <param>s (at least one).
        const std::size_t end = std::min(text_.find("</accessor>", k), text_.size());
        for (std::size_t q = text_.find("<param", k); q < end; q = text_.find("<param", q + 1)) ++a.params;
        accessors.push_back(a);
      }
    }
    unsigned long long largest = 0;
    for (const Accessor& a : accessors) {
      largest = std::max(largest, a.count);
      const auto array = array_size.find(a.source);
      if (array == array_size.end() || a.count == 0) continue;
      // The last element read starts at offset + (count - 1) * stride and
      // takes its params' numbers (one at least); all must lie in the array.
      const unsigned long long stride = std::max<unsigned long long>(a.stride, 1);
      const unsigned long long takes = std::max<unsigned long long>(a.params, 1);
      if (a.offset >= array->second || takes > array->second - a.offset ||
          (array->second - a.offset - takes) / stride < a.count - 1)
        fail(a.at, fmt::format("<accessor> reads {} elements of {} numbers{} from array '{}', which holds {}", a.count,
                               a.stride, a.offset ? fmt::format(" from number {}", a.offset) : "", printable(a.source, 40),
                               array->second));
    }
    // A polygon has no more corners than the file has indices (a vcount of
    // 4,000,000,000 made assimp allocate for them).
    for (const IndexWord& c : counts)
      if (!references && c.value > index_count)
        fail(c.at, fmt::format("<vcount> gives a polygon {} corners, but the file's index lists hold only {} indices",
                               c.value, index_count));
    if (accessors.empty() || index_count == 0) return;
    if (top.value >= largest)
      fail(top.at, fmt::format("<{}> holds index {}, but no source of the file has that many elements (the largest "
                               "has {})",
                               top.element, top.value, largest));
  }

 private:
  static std::string id_text(std::string_view attributes) {
    const auto id = attribute(attributes, "id");
    return id ? fmt::format(" id=\"{}\"", printable(*id, 40)) : "";
  }

  [[noreturn]] void fail(std::size_t at, const std::string& what) const {
    const auto line = 1 + std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(std::min(at, text_.size())), '\n');
    throw MeshImportError(fmt::format("mesh file '{}': line {}: {}", file_.string(), line, what));
  }

  const std::filesystem::path& file_;
  std::string text_;
};

}  // namespace

void check_collada_data(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string start(4096, '\0');
  in.read(start.data(), static_cast<std::streamsize>(start.size()));
  start.resize(static_cast<std::size_t>(in.gcount()));
  std::string lower;
  for (const char c : start) lower += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  if (lower.find("<collada") == std::string::npos) return;
  in.clear();
  in.seekg(0);
  ColladaCheck(file, std::string(std::istreambuf_iterator<char>(in), {})).run();
}

}  // namespace deflect
