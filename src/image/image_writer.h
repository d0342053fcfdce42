#pragma once
// Saving a render: the format follows the file extension, and the target is
// replaced atomically, so an interrupted or failed write never leaves a
// truncated image (or destroys the previous one).
#include <filesystem>
#include <map>
#include <string>

#include "image/image.h"

namespace deflect {

enum class ImageFormat { Png, Exr };

// The format for `path`'s extension (case-insensitive: .png, .exr). Throws
// InputError "<path>: error: unsupported output format '.xyz' (use .png or
// .exr)": callers can check an output path before spending time rendering.
ImageFormat image_format_for(const std::filesystem::path& path);

// PNG: 8-bit sRGB RGBA with tEXt metadata. EXR: float RGBA with string
// attributes. Unsupported extensions and malformed images are refused before
// anything touches the disk; other failures (missing or read-only folder,
// full disk) throw std::runtime_error, leave no temporary file behind and
// leave an existing target untouched.
void write_image_atomically(const Image& image, const std::filesystem::path& out,
                            const std::map<std::string, std::string>& metadata = {});

}  // namespace deflect
