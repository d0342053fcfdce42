#pragma once
// Where a value came from, for error messages. Values that did not come from a
// file (command-line overrides) use a pseudo file name such as
// "--set camera/fov" and line 0, which prints as the name alone.
#include <string>

namespace deflect {

struct SourceLoc {
  std::string file;
  int line = 0;    // 1-based; 0 = no position within `file`
  int column = 0;  // 1-based, in UTF-8 code points

  std::string str() const {
    if (line <= 0) return file;
    // Appends rather than `":" + to_string(...)`: GCC 12 at -O3 raises a
    // false -Wrestrict on operator+(const char*, std::string&&).
    std::string s = file;
    s += ':';
    s += std::to_string(line);
    if (column > 0) {
      s += ':';
      s += std::to_string(column);
    }
    return s;
  }
};

}  // namespace deflect
