#pragma once
// The number lists of a Collada file, checked before assimp reads it.
// assimp 5.2.5 trusts them: a word in a <p> index list ("0 1 2 e 2 3") sent
// it into minutes of work and 12 GB of memory, a <float_array> shorter than
// its accessor reads was read past its end (stray memory as coordinates),
// and a negative index dropped a triangle without a word. So every index
// list (<p>, <vcount>, <v>, <h>) must hold whole numbers 0 or more, the
// indices among them below the largest accessor count of the file; every <float_array> must
// hold as many numbers as its count says; and every accessor must lie
// within the array it reads. Anything else is left to assimp.
#include <filesystem>

namespace deflect {

// Throws MeshImportError naming the file and the line. Files that are not
// Collada (by their first bytes, as assimp tells) are left alone.
void check_collada_data(const std::filesystem::path& file);

}  // namespace deflect
