#pragma once
// The data of an ASCII OFF file, walked against its counts before assimp
// reads it: each vertex and face is a line, and assimp makes up the lines a
// truncated file lacks, clamps face indices into range, and crashed on some
// lines that are not faces (found by the mesh fuzzer). So the file must hold
// every vertex and face its counts promise, each vertex three numbers (plain
// OFF; nOFF's have their own dimension), and each face a count of at least 1
// and that many indices, each naming a vertex of the file.
#include <cstdint>
#include <filesystem>

namespace deflect {

// Throws MeshImportError naming the file and the line; `body`: where the line
// after the counts starts.
void check_off_body(const std::filesystem::path& file, std::uint64_t body, unsigned long long vertices,
                    unsigned long long faces, bool plain_vertices);

}  // namespace deflect
