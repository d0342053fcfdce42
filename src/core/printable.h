#pragma once
// A piece of an input file quoted in a message: at most `max` characters
// (then "..."), bytes that are not printable ASCII as '?', so a broken
// file's binary cannot garble the terminal.
#include <cstddef>
#include <string>
#include <string_view>

namespace deflect {

inline std::string printable(std::string_view text, std::size_t max = 80) {
  std::string out;
  for (const char c : text.substr(0, max)) out += c >= ' ' && c <= '~' ? c : '?';
  return text.size() > max ? out + "..." : out;
}

}  // namespace deflect
