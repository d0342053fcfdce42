#pragma once
// PNG decoding straight through libpng, for the common files (8- or 16-bit
// grey, grey+alpha, RGB, RGBA, not interlaced, no palette or tRNS): rows go
// directly into the warp's buffer. OpenImageIO decodes the same files with
// the same library but through an extra row buffer and conversion, which cost
// a third more time on a 4096x4096 picture; every other file still goes
// through OpenImageIO (ImageReader).
#include <filesystem>
#include <string>

#include "warp/pixel_buffer.h"
#include "warp/row_progress.h"

namespace deflect::warp {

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
