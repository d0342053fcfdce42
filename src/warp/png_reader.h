#pragma once
// PNG decoding straight through libpng, for the common files (8- or 16-bit
// grey, grey+alpha, RGB, RGBA, not interlaced, no palette or tRNS): rows go
// directly into the warp's buffer. OpenImageIO decodes the same files with
// the same library but through an extra row buffer and conversion, which cost
// a third more time on a 4096x4096 picture. The header is read here too, so
// that such a file never loads the OpenImageIO module (image_codec.h); every
// other file goes through it (ImageReader).
#include <filesystem>
#include <optional>
#include <string>

#include "warp/image_codec.h"
#include "warp/pixel_buffer.h"
#include "warp/row_progress.h"

namespace deflect::warp {

// Fills `header` as OpenImageIO would for a PNG that read_png_rows decodes
// (signature checked first, so any file name will do): size, channels,
// alpha, depth, ICC profile and whether the colour space is sRGB. False for
// every other file, which is then left to OpenImageIO. A file that starts as a
// PNG but whose header libpng cannot read also gives false, with libpng's
// words in `broken`: OpenImageIO's PNG reader would print raw "libpng error:"
// lines of its own before our message.
bool read_png_header(const std::filesystem::path& path, ImageHeader& header, std::string& broken);

// For a PNG that read_png_rows does not take and OpenImageIO decodes: what
// libpng finds wrong in it, decoding every row once without keeping any, or
// nothing. OpenImageIO's PNG reader prints raw "libpng error:" lines before
// it reports a broken file, so such a file is refused before it gets there
// (the cost: those rarer files are decoded twice).
std::optional<std::string> png_data_problem(const std::filesystem::path& path);

enum class PngReadResult {
  Done,           // every row decoded into the buffer
  NotApplicable,  // not a file this path handles; nothing was written
  Failed,         // decoding failed part-way; `error` says why
};

// Decodes `path` into `out`, whose first `file_channels` channels per pixel
// receive the file's samples (a further channel, an added alpha, is left as
// it is). Publishes decoded rows to `progress`; stops early if it failed.
PngReadResult read_png_rows(const std::filesystem::path& path, int file_channels, PixelBuffer& out,
                            RowProgress* progress, std::string& error);

}  // namespace deflect::warp
