#pragma once
// How deep JSON text nests, found without parsing it. Parsers that recurse
// once per level (nlohmann's, our location scanner, assimp's glTF reader)
// would overflow the stack on a file of a million '['; this scan is how the
// scene loader and the glTF guard refuse such text first.
#include <cstddef>
#include <string_view>

namespace deflect {

// The offset of the first '[' or '{' that opens level `limit + 1`, or npos.
// Brackets inside strings and inside // and /* */ comments do not count.
std::size_t first_bracket_deeper_than(std::string_view text, std::size_t limit);

}  // namespace deflect
