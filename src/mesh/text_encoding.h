#pragma once
// assimp 5.2.5 reads OBJ, PLY, OFF, STL, Collada and glTF text as UTF-8 (or
// ASCII): a UTF-16 OBJ came back as holding no triangles, a UTF-16 Collada
// file as "malformed XML". Such files are refused by their byte-order mark,
// saying what they are and how to convert them. (Its ASE and AC readers
// convert UTF-16 themselves, so other formats are left to assimp.)
#include <filesystem>

namespace deflect {

// Throws MeshImportError for a UTF-16 or UTF-32 file of a format read as UTF-8.
void check_text_encoding(const std::filesystem::path& file);

}  // namespace deflect
