#pragma once
// The triangle data of a glTF 2.0 file (.gltf with its buffers, or .glb),
// checked before assimp reads it. assimp 5.2.5 repairs faults without a word:
// a face whose index names no vertex is dropped (assimp-testmodels'
// glTF2/IndexOutOfRange), and a vertex list that is not a whole number of
// triangles loses its tail (glTF2/IncorrectVertexArrays); and it reads points
// and lines before it drops them: a line strip without vertices made it ask
// for 64 GB (found by the mesh fuzzer). So every primitive must have a
// POSITION attribute, the data it reads must lie within its buffer view and
// buffer, the buffer must hold the bytes it declares, every index must name a
// vertex, and there must be whole elements of its mode (triangles, lines,
// strips), at least one. Whatever this walk does not understand (glTF 1.0,
// sparse or compressed data, JSON assimp itself will refuse) is left to assimp.
#include <cstddef>
#include <filesystem>
#include <optional>

namespace deflect {

// Throws MeshImportError naming the file, the mesh and the primitive.
// Returns, for a glTF 2.0 file it walked, how many materials the file itself
// has (assimp appends an unnamed default of its own for primitives without one).
std::optional<std::size_t> check_gltf_data(const std::filesystem::path& file);

}  // namespace deflect
