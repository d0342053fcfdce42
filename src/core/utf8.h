#pragma once
// Text from input files made safe to print or parse as UTF-8.
#include <string>
#include <string_view>

namespace deflect {

// `text` with each byte of an invalid UTF-8 sequence (stray continuation
// bytes, truncated, overlong or surrogate forms) replaced by '?'. Messages
// quote input files, whose bytes need not be text; and JSON parsers refuse
// a whole document for one such byte in a string.
std::string valid_utf8(std::string_view text);

}  // namespace deflect
