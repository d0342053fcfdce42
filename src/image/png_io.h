#pragma once
// 8-bit sRGB PNG files through libpng.
#include <filesystem>
#include <map>
#include <string>

#include "image/image.h"

namespace deflect {

// Writes `path` directly (see write_image_atomically for the safe route).
// RGB is sRGB-encoded, alpha stays linear (it is coverage); both are clamped
// to [0,1] and rounded. Metadata become tEXt chunks (iTXt for non-ASCII
// values); keys must be 1-79 printable ASCII characters, no edge spaces.
// Throws std::runtime_error.
void write_png(const Image& image, const std::filesystem::path& path,
               const std::map<std::string, std::string>& metadata = {});

// Reads 8- or 16-bit gray, gray+alpha, RGB, RGBA or palette PNGs into linear
// RGBA. Samples are decoded with the sRGB curve unless the file declares a
// different gamma (gAMA without sRGB). Throws std::runtime_error.
Image read_png(const std::filesystem::path& path);

}  // namespace deflect
