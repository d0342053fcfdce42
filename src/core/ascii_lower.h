#pragma once
// Lower-cases ASCII letters (file extensions, header keywords, units); other
// bytes stay as they are, whatever the C locale.
#include <string>

namespace deflect {

inline std::string ascii_lower(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

}  // namespace deflect
