#pragma once
// Writes a grid as a NRRD file (float32, little-endian, gzip-encoded data
// attached after the header; "space directions" and "space origin" from the
// voxel-to-world map), which read_nrrd and most volume tools read back.
// The target is replaced atomically: a failed write leaves it as it was.
#include <filesystem>
#include <string>

#include "volume/volume_grid.h"

namespace deflect {

// Throws std::runtime_error when the file cannot be written.
void write_nrrd(const VolumeGrid& grid, const std::filesystem::path& target, const std::string& content = "");

}  // namespace deflect
