#include "scene/json/json_document.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <system_error>
#include <type_traits>

#include "core/printable.h"
#include "scene/json/did_you_mean.h"
#include "scene/json/input_error.h"
#include "scene/json/json_nesting.h"
#include "scene/json/json_reader.h"
#include "scene/json/location_scanner.h"
#include "scene/json/pointer.h"

namespace deflect {
namespace {

// nlohmann's own DOM builder, except that a syntax error is recorded rather
// than thrown: the thrown exceptions carry no byte offset for some errors
// (number overflow, 406), and we want one for every error. Hiding the base's
// parse_error works because sax_parse calls the handler statically, by type.
class RecordingDomParser : public nlohmann::detail::json_sax_dom_parser<nlohmann::json> {
 public:
  explicit RecordingDomParser(nlohmann::json& result)
      : nlohmann::detail::json_sax_dom_parser<nlohmann::json>(result, /*allow_exceptions=*/false) {}

  template <class Exception>
  bool parse_error(std::size_t position, const std::string& last_token, const Exception& ex) {
    failed = true;
    message = ex.what();
    // Syntax errors point at the last character read (position is 1-based);
    // an out-of-range number points just past itself, so go to its start.
    if constexpr (std::is_same_v<Exception, nlohmann::detail::parse_error>) {
      offset = position > 0 ? position - 1 : 0;
    } else {
      offset = position >= last_token.size() ? position - last_token.size() : 0;
    }
    return false;
  }

  bool failed = false;
  std::size_t offset = 0;
  std::string message;
};

// "[json.exception.parse_error.101] parse error at line 1, column 4: syntax
// error ..." -> "syntax error ...": we print our own position in front.
std::string bare_message(std::string what) {
  if (!what.empty() && what[0] == '[') {
    const std::size_t close = what.find("] ");
    if (close != std::string::npos) what.erase(0, close + 2);
  }
  if (what.rfind("parse error", 0) == 0) {
    const std::size_t colon = what.find(": ");
    if (colon != std::string::npos) what.erase(0, colon + 2);
  }
  return what;
}

bool is_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

// A value "looks like JSON" when its first character can only start JSON
// (or a mistyped number); then a parse failure is reported, not papered over
// by turning the text into a string.
bool looks_like_json(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return false;
  const char c = text[first];
  return c == '{' || c == '[' || c == '"' || c == '-' || c == '+' || c == '.' ||
         (c >= '0' && c <= '9');
}

const std::string kTooDeep = fmt::format("nested deeper than {} levels (the limit on JSON nesting)", kMaxJsonDepth);

}  // namespace

JsonDocument JsonDocument::parse(std::string text, std::string file_name) {
  JsonDocument doc;
  doc.file_name_ = std::move(file_name);
  doc.origins_.push_back(doc.file_name_);

  // The JSON reader stops at a NUL byte as at the end of the text, so a
  // scene followed by a NUL and anything at all was accepted.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    const TextPos at = position_at(text, nul);
    fail_at({doc.file_name_, at.line, at.column}, "a NUL byte: a scene is JSON text");
  }
  if (const std::size_t deep = first_bracket_deeper_than(text, kMaxJsonDepth); deep != std::string_view::npos) {
    const TextPos at = position_at(text, deep);
    fail_at({doc.file_name_, at.line, at.column}, kTooDeep);
  }

  RecordingDomParser handler(doc.json_);
  nlohmann::json::sax_parse(text, &handler, nlohmann::json::input_format_t::json,
                            /*strict=*/true, /*ignore_comments=*/true);
  if (handler.failed) {
    const TextPos at = position_at(text, handler.offset);
    std::string message = bare_message(handler.message);
    // The commonest slip from other formats: [1, 2,] and {"a": 1,}.
    if (handler.offset < text.size() && (text[handler.offset] == '}' || text[handler.offset] == ']')) {
      std::size_t before = handler.offset;
      while (before > 0 && std::string_view(" \t\r\n").find(text[before - 1]) != std::string_view::npos) --before;
      if (before > 0 && text[before - 1] == ',') message += " (JSON allows no comma before a closing bracket)";
    }
    fail_at({doc.file_name_, at.line, at.column}, message);
  }

  const ScannedLocations scanned = scan_locations(text);
  if (const auto& repeat = scanned.repeated_key)
    fail_at({doc.file_name_, repeat->again.line, repeat->again.column},
            fmt::format("key \"{}\" appears twice in one object (first at line {}, column {}); give each key once",
                        printable(repeat->key, 60), repeat->first.line, repeat->first.column));
  for (const auto& [pointer, pos] : scanned.values)
    doc.values_[pointer] = {pos.line, pos.column, 0};
  for (const auto& [pointer, pos] : scanned.keys) doc.keys_[pointer] = {pos.line, pos.column, 0};
  return doc;
}

namespace {

// Read in blocks up to a cap: a scene holds settings and names of data
// files, and even a million inline deflectors take about 100 MB; without a
// cap, /dev/zero given as the scene filled the memory.
constexpr std::size_t kMostBytes = std::size_t{256} << 20;
constexpr const char* kTooLarge =
    "scene file is larger than 256 MiB (scenes name their meshes and volumes; they do not hold them)";

std::string read_capped(std::istream& in, const std::string& name) {
  std::string text;
  char block[1 << 16];
  while (in.read(block, sizeof block) || in.gcount() > 0) {
    text.append(block, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMostBytes) fail_at({name}, kTooLarge);
  }
  if (in.bad()) fail_at({name}, "cannot read scene file (read error)");
  return text;
}

}  // namespace

JsonDocument JsonDocument::load(const std::filesystem::path& path) {
  if (path == "-") return parse(read_capped(std::cin, kStdinName), kStdinName);
  const std::string name = path.string();
  std::error_code ec;
  // Opening a folder "succeeds" on Linux and only reading fails; say it plainly.
  if (std::filesystem::is_directory(path, ec)) {
    fail_at({name}, "cannot open scene file (it is a folder)");
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    fail_at({name}, std::string("cannot open scene file (") +
                        (err != 0 ? std::strerror(err) : "unknown reason") + ")");
  }
  // A regular file says its size: refused before a byte of it is read.
  if (std::filesystem::is_regular_file(path, ec) && std::filesystem::file_size(path, ec) > kMostBytes && !ec)
    fail_at({name}, kTooLarge);
  return parse(read_capped(in, name), name);
}

SourceLoc JsonDocument::to_loc(const Mark& mark) const {
  return {origins_[mark.origin], mark.line, mark.column};
}

bool JsonDocument::is_array_at(const std::string& pointer) const {
  try {  // the pointers are the document's own; a malformed one is simply no array
    const nlohmann::json::json_pointer at(pointer);
    return json_.contains(at) && json_.at(at).is_array();
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

SourceLoc JsonDocument::location(const std::string& pointer) const {
  std::string p = pointer;
  while (true) {
    const auto it = values_.find(p);
    if (it != values_.end()) {
      // An array from the file with elements set on the command line
      // (--set deflectors/0/gravity/1=0.9): a problem with the array as a
      // whole is most likely the override's, so it is named, the last one.
      if (it->second.origin == 0 && is_array_at(p)) {
        std::size_t latest = 0;
        const std::string prefix = p + "/";
        for (auto e = values_.lower_bound(prefix); e != values_.end() && e->first.compare(0, prefix.size(), prefix) == 0; ++e)
          latest = std::max(latest, e->second.origin);
        if (latest > 0) return {origins_[latest]};
      }
      return to_loc(it->second);
    }
    if (p.empty()) return {file_name_};
    const std::size_t slash = p.rfind('/');
    p.erase(slash == std::string::npos ? 0 : slash);
  }
}

SourceLoc JsonDocument::key_location(const std::string& pointer) const {
  const auto it = keys_.find(pointer);
  return it != keys_.end() ? to_loc(it->second) : location(pointer);
}

void JsonDocument::forget_subtree(const std::string& pointer) {
  for (auto* map : {&values_, &keys_}) {
    map->erase(pointer);
    const std::string prefix = pointer + "/";
    auto it = map->lower_bound(prefix);
    while (it != map->end() && it->first.compare(0, prefix.size(), prefix) == 0) {
      it = map->erase(it);
    }
  }
}

void JsonDocument::apply_override(const std::string& assignment, const std::string& flag) {
  const SourceLoc here{flag.empty() ? "--set " + assignment : flag};
  const std::size_t equals = assignment.find('=');
  if (equals == std::string::npos) fail_at(here, "expected PATH=JSON (no '=' found)");
  const std::string path = assignment.substr(0, equals);
  const std::string value_text = assignment.substr(equals + 1);

  // Split into segments, remembering where each ends so messages can quote
  // the path exactly as typed up to the failing segment.
  const std::size_t begin = (!path.empty() && path[0] == '/') ? 1 : 0;
  std::vector<std::string> tokens;
  std::vector<std::size_t> ends;
  for (std::size_t start = begin;;) {
    const std::size_t slash = path.find('/', start);
    const std::size_t end = slash == std::string::npos ? path.size() : slash;
    if (end == start) {
      fail_at(here, path.size() == begin ? std::string("missing path before '='")
                                         : "'" + path + "': empty path segment");
    }
    for (std::size_t t = path.find('~', start); t < end; t = path.find('~', t + 2))
      if (t + 1 >= end || (path[t + 1] != '0' && path[t + 1] != '1'))
        fail_at(here, "'" + path + "': '~' must be followed by 0 (for a ~ in a key) or 1 (for a /)");
    tokens.push_back(unescape_pointer_token(std::string_view(path).substr(start, end - start)));
    ends.push_back(end);
    if (slash == std::string::npos) break;
    start = slash + 1;
  }

  if (first_bracket_deeper_than(value_text, kMaxJsonDepth) != std::string_view::npos) fail_at(here, path + ": value " + kTooDeep);
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(value_text, nullptr, true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::exception& e) {
    if (looks_like_json(value_text)) {
      fail_at(here, path + ": invalid JSON value: " + bare_message(e.what()) +
                        "; if it is text, quote it: --set '" + path + "=\"...\"'");
    }
    value = value_text;
  }

  nlohmann::json* node = &json_;
  std::string pointer;
  bool in_object = false;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string& token = tokens[i];
    const std::string shown = path.substr(0, ends[i]);
    const bool last = i + 1 == tokens.size();
    if (node->is_object()) {
      pointer = child_pointer(pointer, token);
      in_object = true;
      if (last) {
        (*node)[token] = std::move(value);
        break;
      }
      const auto it = node->find(token);
      if (it == node->end()) {
        std::vector<std::string> keys;
        for (const auto& item : node->items()) keys.push_back(item.key());
        const auto suggestion = closest_match(token, keys);
        fail_at(here, shown + ": no such key" +
                          (suggestion ? "; did you mean \"" + *suggestion + "\"?" : std::string()));
      }
      node = &*it;
    } else if (node->is_array()) {
      const std::size_t size = node->size();
      std::size_t index = size;  // "-" appends, as in RFC 6902
      if (token != "-") {
        if (!is_digits(token) || (token.size() > 1 && token[0] == '0')) {
          fail_at(here, shown + ": expected an array index, got \"" + token + "\"");
        }
        index = token.size() > 18 ? SIZE_MAX : static_cast<std::size_t>(std::stoull(token));
      }
      if (last ? index > size : index >= size) {
        fail_at(here, shown + ": index " + token + " out of range (the array has " +
                          std::to_string(size) + (size == 1 ? " element" : " elements") +
                          (last ? "; " + std::to_string(size) + " appends)" : ")"));
      }
      pointer = element_pointer(pointer, index);
      in_object = false;
      if (last) {
        if (index == size) {
          node->push_back(std::move(value));
        } else {
          (*node)[index] = std::move(value);
        }
        break;
      }
      node = &(*node)[index];
    } else {
      const std::string parent = i == 0 ? std::string("the document") : path.substr(0, ends[i - 1]);
      fail_at(here,
              shown + ": " + parent + " is " + json_type_phrase(*node) + ", which has no members");
    }
  }

  // The new value (and anything under it) now comes from the command line.
  forget_subtree(pointer);
  origins_.push_back(flag.empty() ? "--set " + path : flag);
  const Mark mark{0, 0, origins_.size() - 1};
  values_[pointer] = mark;
  if (in_object) keys_[pointer] = mark;
}

}  // namespace deflect
