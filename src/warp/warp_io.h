#pragma once
// Image files for `deflect warp`: any channel count and depth in, the same
// out (8- and 16-bit PNG, JPEG, TIFF, half/float EXR). Plain 8- and 16-bit
// PNG is read and written by our own code; everything else goes through
// OpenImageIO in a module loaded on first use (image_codec.h), so that a
// PNG-to-PNG warp never loads it. Both directions stream rows through a
// RowProgress, so decoding, warping and encoding can overlap. Values are kept
// as stored: colour is not linearised, and alpha stays as the file has it
// (straight in PNG and TIFF, premultiplied in EXR) because OpenImageIO is
// told not to (un)premultiply.
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "image/temporary_file.h"
#include "warp/image_codec.h"
#include "warp/pixel_buffer.h"
#include "warp/png_writer.h"
#include "warp/row_progress.h"

namespace deflect::warp {

struct OutputFormat {
  std::string oiio_name;  // "png", "jpeg", "tiff", "openexr"
  std::string label;      // "PNG", ... for messages
  int min_channels = 1, max_channels = 1 << 30;
  bool three_or_one = false;  // JPEG: 1 or 3 channels, so no alpha
};

// By extension, case-insensitive: .png .jpg .jpeg .tif .tiff .exr.
std::optional<OutputFormat> output_format_for(const std::filesystem::path& path);
inline constexpr const char* kOutputFormatList = ".png, .jpg, .jpeg, .tif, .tiff or .exr";

// Throws InputError "<path>: error: ..." when `format` cannot hold `channels`.
void check_channels_fit(const OutputFormat& format, int channels, const std::filesystem::path& path);

class ImageReader {
 public:
  // Opens the file and checks its header against warp_limits.h before any
  // allocation; `add_alpha` appends an opaque alpha channel when the file has
  // none. Throws InputError "<path>: error: ..." (missing, unreadable, not an
  // image, too large).
  // Refuses an image whose input and output buffers together exceed `max_memory` bytes.
  ImageReader(const std::filesystem::path& path, bool add_alpha, std::uint64_t max_memory);
  ~ImageReader();

  const PixelLayout& layout() const { return layout_; }  // in memory, alpha added
  const ImageHeader& header() const { return header_; }  // as in the file
  bool alpha_added() const { return alpha_added_; }
  // The file as the OpenImageIO module opened it, for writers that carry its
  // attributes over: opened (and the module loaded) on the first call when
  // the header was read without it. Thread-safe; throws like the constructor.
  ImageSource& codec_source() const;

  // Decodes every row into `out` (of layout()), publishing progress as it
  // goes. On a decoding error it fails `progress` and throws InputError.
  void read(PixelBuffer& out, RowProgress* progress = nullptr);

 private:
  std::filesystem::path path_;
  ImageHeader header_;
  PixelLayout layout_;
  bool alpha_added_ = false;
  mutable std::mutex source_mutex_;               // the decoder and the writers may both ask for it
  mutable std::unique_ptr<ImageSource> source_;  // null: a plain PNG, not opened through the module
};

struct WriteSettings {
  int png_level = 1;  // zlib level 0-9; 1 encodes about 8x faster than OpenImageIO's default 6
  // "Software" and the deflect:* keys: PNG text chunks, attributes elsewhere.
  std::vector<std::pair<std::string, std::string>> metadata;
};

// One output file, written to a hidden temporary sibling and renamed into
// place only by commit(); destroyed uncommitted, it leaves nothing behind.
// 8- and 16-bit PNG goes through the parallel encoder (png_writer.h), every
// other format through the OpenImageIO module.
class FrameWriter {
 public:
  FrameWriter(const OutputFormat& format, const std::filesystem::path& target, const ImageReader& source,
              const WriteSettings& settings);
  ~FrameWriter();

  // Encodes rows of `image` as `progress` publishes them (all at once when
  // it is null). Throws std::runtime_error on a write error or when the
  // producer fails.
  void write(const PixelBuffer& image, RowProgress* progress = nullptr);
  void commit() { temp_->commit(); }
  const std::filesystem::path& target() const { return temp_->target(); }

 private:
  std::unique_ptr<TemporaryFile> temp_;
  std::unique_ptr<ImageSink> sink_;  // null: PNG through write_png_parallel
  PngMetadata png_;
  int png_level_ = 1;
};

}  // namespace deflect::warp
