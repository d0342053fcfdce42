#pragma once
// Some assimp readers trust the element counts in a file's header and reserve
// memory for them before reading one element: assimp-testmodels'
// invalid/OutOfMemory.off (300 bytes, claiming 353,535,235,358 vertices) takes
// minutes and gigabytes to refuse, and an ASCII PLY header can do the same.
// For those formats (OFF, PLY) the declared counts are checked against the
// file's size first: every element needs a few bytes, so a count the file is
// too short to hold is refused at once. Then the data are walked against the
// header (ASCII OFF here, PLY in ply_body.h): assimp makes up missing
// elements, clamps stray OFF indices and, on garbage binary PLY lists, writes
// past its buffers. Other formats are left to assimp.
#include <cstdint>
#include <filesystem>

namespace deflect {

// Throws MeshImportError (naming the file) for impossible declared counts,
// and for data that do not match them. The format is recognised by the
// file's first bytes, as assimp does.
void check_declared_counts(const std::filesystem::path& file);

// The counts an OFF or PLY header declares (zeros for other files), its
// impossible counts refused as above; the data are not read.
struct DeclaredCounts {
  std::uint64_t vertices = 0, faces = 0;
};
DeclaredCounts declared_counts(const std::filesystem::path& file);

}  // namespace deflect
