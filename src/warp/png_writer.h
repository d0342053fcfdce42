#pragma once
// PNG encoding on all cores. zlib deflates one stream on one core, and at
// 4096x4096 that is most of a warp's time; here the rows are cut into chunks
// of about a megabyte, each deflated on its own (as pigz does): every chunk
// but the last ends on a byte boundary with a non-final block, so their
// concatenation is one valid deflate stream, and the Adler-32 checksums of
// the chunks combine into the stream's. Rows are taken as the warp finishes
// them, so encoding overlaps warping and decoding.
//
// Filter "up" on every row: the cheapest PNG filter to apply and, at zlib
// level 1, as small as libpng's adaptive choice on photographs.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "warp/pixel_buffer.h"
#include "warp/row_progress.h"

namespace deflect::warp {

struct PngMetadata {
  // Text chunks, keyword and value: tEXt when the value is ASCII, else iTXt (UTF-8).
  std::vector<std::pair<std::string, std::string>> text;
  std::vector<unsigned char> icc;  // an iCCP chunk when not empty
  bool srgb = false;              // an sRGB chunk (perceptual intent)
  double gamma = 0;               // a gAMA chunk when neither of those and > 0
  std::uint32_t density_x = 0, density_y = 0;  // a pHYs chunk when both > 0
  bool density_per_metre = false;
};

// 8- or 16-bit samples with 1 to 4 channels (grey, grey+alpha, RGB, RGBA).
bool png_writer_handles(const PixelLayout& layout);

// Writes `image` as a PNG file at `path`, rows as `progress` publishes them
// (all at once when it is null). Throws std::runtime_error on a write error
// or when the producer fails; the caller removes the partial file.
void write_png_parallel(const PixelBuffer& image, const std::filesystem::path& path, int level,
                        const PngMetadata& metadata, RowProgress* progress);

}  // namespace deflect::warp
