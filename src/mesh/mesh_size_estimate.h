#pragma once
// How large a mesh file's mesh will be, told before assimp reads it, so that a
// file over --max-memory is refused before its reader allocates gigabytes (a
// 61 MB OBJ of 2 million triangles took 1.2 GB and 14 s to be refused after
// import). What the file itself says, cheaply: a binary STL's triangle count,
// PLY and OFF headers' face and vertex counts, an OBJ's `f` and `v` lines.
// Those are lower bounds (a polygon makes one triangle or more); other formats
// give none. PLY and OFF headers are read by the mesh guard (mesh_file_guard.h),
// which refuses counts the file cannot hold. The file's own size counts in any case: assimp holds the whole
// file in memory while it reads.
#include <cstdint>
#include <filesystem>

namespace deflect {

struct MeshSizeEstimate {
  std::uint64_t file_bytes = 0;
  std::uint64_t triangles = 0;  // at least this many (0: not known)
  std::uint64_t vertices = 0;   // at least this many (0: not known)
};

// Throws MeshImportError for a PLY or OFF header with impossible counts.
MeshSizeEstimate estimate_mesh_size(const std::filesystem::path& file);

}  // namespace deflect
