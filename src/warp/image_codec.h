#pragma once
// The boundary between `deflect warp` and OpenImageIO. OpenImageIO and its
// 200-odd shared libraries live in a module (src/warp/oiio/, built as
// libdeflect_oiio.so) that is loaded only when a file needs it, so starting
// the binary, rendering and PNG-to-PNG warps never pay for loading them.
// Only this header is shared by both sides: plain types and virtual calls,
// no exceptions across the boundary (errors come back as strings, and the
// caller words and throws them).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "warp/pixel_buffer.h"

namespace deflect::warp {

// What the warp needs to know of an input file before reading it.
struct ImageHeader {
  int width = 0, height = 0, channels = 0;
  int alpha_channel = -1;              // -1: none
  SampleType type = SampleType::U8;    // in memory: 8 and 16 bits stay, 32-bit integers and doubles
                                       // make double, anything else is float
  bool deep = false;
  int depth = 1;                       // > 1: a volume image
  bool png = false;                    // a PNG, which png_reader may decode directly
  // > 0: read_rows must be asked for whole strips (or rows of tiles) of this
  // many rows (a range may also end at the last row), never for a single
  // row. OpenImageIO 2.4 reads a TIFF of 64-bit samples right only strip by
  // strip: a range that starts or ends inside a strip, or one row, comes back
  // untouched with success (its line reader skips the copy for 64 bits), so
  // the warp wrote zeros; a one-row such file is refused when it is opened.
  // Tiled files are read by tiles, as scanlines crash OpenImageIO 2.4.
  int strip_rows = 0;
  std::vector<unsigned char> icc;      // ICC profile, carried into PNG output
  bool srgb = false;                   // the file's colour space is sRGB
  // What else PNG output carries over: descriptive text under PNG's keywords
  // (Title, Author, Description, Copyright, ...; not Software, which says who
  // wrote the file, nor deflect's own keys), the pixel density, and a gamma
  // that is not sRGB's (PNG's gAMA: 0 when the file has none).
  std::vector<std::pair<std::string, std::string>> text;
  std::uint32_t density_x = 0, density_y = 0;  // pixels per unit; 0: not given
  bool density_per_metre = false;             // else the unit is unknown (an aspect ratio)
  double gamma = 0;
};

// Whether a text key of an input is carried into an output: neither Software
// (the output's writer) nor deflect's provenance, which each run writes anew.
inline bool carried_text_key(const std::string& key) {
  return !key.empty() && key != "Software" && key.rfind("deflect:", 0) != 0;
}

// An input file, opened and its header read.
class ImageSource {
 public:
  virtual ~ImageSource() = default;
  virtual const ImageHeader& header() const = 0;
  // Rows [y0, y1) of the file's channels as `type`, values as stored (no
  // (un)premultiplication). False with `error` set on a decoding error.
  virtual bool read_rows(int y0, int y1, SampleType type, std::byte* data, std::size_t pixel_stride,
                         std::size_t row_stride, std::string& error) = 0;
  virtual void close() = 0;
};

// What an output file is to hold; the source gives channel names, sample
// types and the attributes worth carrying over (colour space, resolution...).
struct SinkRequest {
  std::string format;  // "png", "jpeg", "tiff", "openexr"
  PixelLayout layout;  // of the warped image
  bool alpha_added = false;
  int png_level = 1;
  std::vector<std::pair<std::string, std::string>> metadata;
};

// An output file, written in row order.
class ImageSink {
 public:
  virtual ~ImageSink() = default;  // closes the file if it is open
  virtual bool open(const std::string& path, std::string& error) = 0;
  virtual bool write_rows(int y0, int y1, SampleType type, const std::byte* data, std::size_t row_stride,
                          std::string& error) = 0;
  virtual bool close(std::string& error) = 0;
};

class ImageCodec {
 public:
  // Null with `error` set when the file cannot be opened as an image.
  virtual std::unique_ptr<ImageSource> open(const std::string& path, std::string& error) = 0;
  // `source` comes from this codec's open(). Null with `error` set when
  // there is no writer for the format.
  virtual std::unique_ptr<ImageSink> create_writer(const SinkRequest& request, const ImageSource& source,
                                                   std::string& error) = 0;

 protected:
  ~ImageCodec() = default;  // the module owns its one instance
};

// The module's one exported symbol; the version guards against a stale
// module left next to a newer binary.
inline constexpr int kImageCodecVersion = 3;  // 2: ImageHeader::strip_rows; 3: SampleType::F64
inline constexpr const char* kImageCodecFactory = "deflect_image_codec";
using ImageCodecFactory = ImageCodec* (*)(int version);

}  // namespace deflect::warp
