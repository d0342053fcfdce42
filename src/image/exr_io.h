#pragma once
// Linear float RGBA OpenEXR files: the lossless output, for compositing and
// for tests that need exact values.
#include <filesystem>
#include <map>
#include <string>

#include "image/image.h"

namespace deflect {

// Writes `path` directly (see write_image_atomically for the safe route):
// 32-bit float channels R, G, B, A, ZIP compressed, metadata as string
// attributes (names must not clash with the standard header attributes).
// Throws std::runtime_error.
void write_exr(const Image& image, const std::filesystem::path& path,
               const std::map<std::string, std::string>& metadata = {});

// Reads any scanline or tiled EXR's R, G, B, A into floats (missing colour
// channels read as 0, missing alpha as 1). Throws std::runtime_error.
Image read_exr(const std::filesystem::path& path);

}  // namespace deflect
