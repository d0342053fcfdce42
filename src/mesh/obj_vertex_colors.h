#pragma once
// Whether an OBJ file gives every vertex a colour ("v x y z r g b"). assimp
// keeps OBJ vertex colours in a list of their own, filled from the lines that
// have them, and matches it to the vertices by number: where some "v" lines
// have colours and others not, the colours land on the wrong vertices and the
// rest come out black. The importer uses OBJ vertex colours only when all of
// them are there.
#include <filesystem>

namespace deflect {

bool obj_colors_every_vertex(const std::filesystem::path& file);

}  // namespace deflect
