#pragma once
// nlohmann::json keeps no source positions, so once a text has parsed this
// scanner walks it a second time and records where every value and every
// object key starts, keyed by JSON pointer ("" is the root). Doing it as a
// separate pass keeps the parser itself nlohmann's, so what is accepted and
// what the values are never differ from plain nlohmann::json::parse.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace deflect {

struct TextPos {
  int line = 1;    // 1-based
  int column = 1;  // 1-based, in UTF-8 code points (what editors show)
};

struct ScannedLocations {
  std::map<std::string, TextPos> values;
  std::map<std::string, TextPos> keys;  // object members only
  // The first key that appears twice in one object, if any (JSON leaves its
  // meaning open; nlohmann keeps the last and drops the first without a word).
  struct Repeat {
    std::string key;
    TextPos first, again;
  };
  std::optional<Repeat> repeated_key;
};

// `text` must be JSON that nlohmann accepted with comments allowed. On other
// input the result is merely partial: the scanner never throws or overruns.
// With duplicate keys the last one wins, as in nlohmann's DOM, and the first
// repeat is noted.
ScannedLocations scan_locations(std::string_view text);

// Line and column of the byte at `offset` (clamped to the end of the text).
TextPos position_at(std::string_view text, std::size_t offset);

}  // namespace deflect
