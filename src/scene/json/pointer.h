#pragma once
// JSON pointer strings (RFC 6901) as used for source locations and messages:
// "" is the root, "/camera/fov" a member, "/objects/0" an array element.
#include <cstddef>
#include <string>
#include <string_view>

namespace deflect {

// "~" -> "~0" and "/" -> "~1", so any key can sit in a pointer.
std::string escape_pointer_token(std::string_view token);
// The inverse; a malformed "~x" is kept literally (this is for user-typed
// paths, where being lenient beats a confusing error).
std::string unescape_pointer_token(std::string_view token);

std::string child_pointer(std::string_view parent, std::string_view key);
std::string element_pointer(std::string_view parent, std::size_t index);
// "/a/b" -> "/a", "/a" -> "", "" -> "".
std::string parent_pointer(std::string_view pointer);
// For messages: the root shows as "/" rather than as nothing.
std::string display_pointer(std::string_view pointer);

}  // namespace deflect
