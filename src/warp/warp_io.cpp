#include "warp/warp_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <stdexcept>

#include "core/ascii_lower.h"
#include "core/located_error.h"
#include "scene/json/input_error.h"
#include "scene/memory_limit.h"
#include "warp/exr_header_check.h"
#include "warp/image_codec_loader.h"
#include "warp/png_reader.h"
#include "warp/png_writer.h"
#include "warp/warp_limits.h"

namespace deflect::warp {
namespace {

[[noreturn]] void fail_file(const std::filesystem::path& path, const std::string& message) {
  throw InputError(path.string() + ": error: " + message);
}

}  // namespace

std::optional<OutputFormat> output_format_for(const std::filesystem::path& path) {
  const std::string ext = ascii_lower(path.extension().string());
  if (ext == ".png") return OutputFormat{"png", "PNG", 1, 4, false};
  if (ext == ".jpg" || ext == ".jpeg") return OutputFormat{"jpeg", "JPEG", 1, 3, true};
  if (ext == ".tif" || ext == ".tiff") return OutputFormat{"tiff", "TIFF", 1, kMaxChannels, false};
  if (ext == ".exr") return OutputFormat{"openexr", "OpenEXR", 1, kMaxChannels, false};
  return std::nullopt;
}

void check_channels_fit(const OutputFormat& format, int channels, const std::filesystem::path& path) {
  const bool fits = format.three_or_one ? (channels == 1 || channels == 3)
                                        : (channels >= format.min_channels && channels <= format.max_channels);
  if (fits) return;
  if (format.three_or_one)
    fail_file(path, fmt::format("{} holds 1 or 3 channels (no alpha), the image has {}; write .png, .tif or .exr "
                                "to keep them all",
                                format.label, channels));
  fail_file(path, fmt::format("{} holds {} to {} channels, the image has {}; write .tif or .exr", format.label,
                              format.min_channels, format.max_channels, channels));
}

ImageReader::ImageReader(const std::filesystem::path& path, bool add_alpha, std::uint64_t max_memory)
    : path_(path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail_file(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) fail_file(path, "is a folder, not an image");
  // The file is opened more than once (its signature, then the decoder) and
  // must end: a FIFO would block the second open, /dev/zero never ends, and
  // a pipe's bytes are gone once read. Refused here, as mesh files are.
  if (!std::filesystem::is_regular_file(path, ec))
    fail_file(path, "is not a regular file (a pipe, FIFO or device cannot be warped: save it to a file first)");
  // A plain PNG is read without the module; anything else (and any PNG our
  // reader does not take) goes to OpenImageIO, whose words say what is wrong.
  std::string broken_png;
  if (!read_png_header(path, header_, broken_png)) {
    if (!broken_png.empty()) fail_file(path, "not a valid PNG file: " + broken_png);
    if (const auto problem = exr_header_problem(path)) fail_file(path, "not a valid OpenEXR file: " + *problem);
    std::string error;
    source_ = image_codec().open(path.string(), error);
    if (!source_) fail_file(path, "cannot read the image (" + error + ")");
    header_ = source_->header();
  }
  const ImageHeader& h = header_;
  if (h.deep) fail_file(path, "deep images are not supported");
  if (h.depth > 1) fail_file(path, "volume images (depth > 1) are not supported");
  if (h.width < 1 || h.height < 1 || h.width > kMaxImageSide || h.height > kMaxImageSide)
    fail_file(path, fmt::format("{}x{} pixels: each side must lie in 1..{}", h.width, h.height, kMaxImageSide));
  const auto pixels = static_cast<std::int64_t>(h.width) * h.height;
  if (pixels > kMaxImagePixels)
    fail_file(path, fmt::format("{}x{} pixels exceeds the limit of {} pixels", h.width, h.height, kMaxImagePixels));
  if (h.channels < 1 || h.channels > kMaxChannels)
    fail_file(path, fmt::format("{} channels: must lie in 1..{}", h.channels, kMaxChannels));

  alpha_added_ = add_alpha && h.alpha_channel < 0;
  layout_ = {h.width, h.height, h.channels + (alpha_added_ ? 1 : 0), h.type};
  if (alpha_added_ && layout_.channels > kMaxChannels)
    fail_file(path, fmt::format("{} channels plus alpha exceeds the limit of {}", h.channels, kMaxChannels));
  // The warp holds the input and the output in memory at once.
  const double bytes = 2.0 * static_cast<double>(layout_.total_bytes());
  if (const std::string excess =
          memory_excess(bytes, max_memory,
                        fmt::format("warping {}x{} pixels of {} {} channels (input and output)", h.width,
                                    h.height, layout_.channels, sample_type_name(layout_.type)));
      !excess.empty())
    fail_file(path, excess);
}

ImageReader::~ImageReader() = default;

ImageSource& ImageReader::codec_source() const {
  const std::lock_guard lock(source_mutex_);
  if (!source_) {
    std::string error;
    source_ = image_codec().open(path_.string(), error);
    if (!source_) fail_file(path_, "cannot read the image (" + error + ")");
  }
  return *source_;
}

namespace {

// Sets the last channel of rows [y0, y1) to the type's maximum (opaque).
void fill_alpha(PixelBuffer& out, int y0, int y1) {
  const std::size_t px = out.layout().pixel_bytes(), sb = sample_bytes(out.layout().type);
  std::byte opaque[8];
  const std::uint8_t a8 = 255;
  const std::uint16_t a16 = 65535;
  const float af = 1.0f;
  const double ad = 1.0;  // a double image's integers are held as v / their maximum: 1 is opaque
  std::memcpy(opaque,
              out.layout().type == SampleType::U8    ? static_cast<const void*>(&a8)
              : out.layout().type == SampleType::U16 ? static_cast<const void*>(&a16)
              : out.layout().type == SampleType::F32 ? static_cast<const void*>(&af)
                                                     : static_cast<const void*>(&ad),
              sb);
  for (int r = y0; r < y1; ++r)
    for (std::byte* p = out.row(r) + px - sb; p < out.row(r) + out.row_bytes(); p += px) std::memcpy(p, opaque, sb);
}

}  // namespace

void ImageReader::read(PixelBuffer& out, RowProgress* progress) {
  if (!(out.layout() == layout_)) throw std::invalid_argument("ImageReader::read: buffer layout differs");
  if (header_.png) {
    // The alpha goes in first: rows are published as soon as they are decoded.
    if (alpha_added_) fill_alpha(out, 0, layout_.height);
    std::string error;
    switch (read_png_rows(path_, header_.channels, out, progress, error)) {
      case PngReadResult::Done:
        if (const std::lock_guard lock(source_mutex_); source_) source_->close();
        return;
      case PngReadResult::Failed:
        if (progress) progress->fail();
        fail_file(path_, "cannot decode the image (" + error + ")");
      case PngReadResult::NotApplicable:  // OpenImageIO below, once libpng finds the file whole
        if (const auto problem = png_data_problem(path_)) {
          if (progress) progress->fail();
          fail_file(path_, "cannot decode the image (" + *problem + ")");
        }
        break;
    }
  }
  // Small chunks keep the warp close behind the decoder. A source that reads
  // only whole strips (ImageHeader::strip_rows) gets whole strips, at least
  // 32 rows, and no last chunk of a single row.
  constexpr int kChunk = 32;
  const int strip = header_.strip_rows;
  const int step = strip > 0 ? (kChunk + strip - 1) / strip * strip : kChunk;
  const std::size_t px = layout_.pixel_bytes();
  ImageSource* source = nullptr;
  try {
    source = &codec_source();
    for (int y = 0, y1 = 0; y < layout_.height; y = y1) {
      if (progress && progress->failed()) return;  // the warp gave up: stop decoding
      y1 = std::min(layout_.height, y + step);
      if (strip > 0 && layout_.height - y1 == 1) y1 = layout_.height;
      std::string error;
      if (!source->read_rows(y, y1, layout_.type, out.row(y), px, out.row_bytes(), error))
        fail_file(path_, "cannot decode the image (" + error + ")");
      if (alpha_added_) fill_alpha(out, y, y1);  // the slot the file did not fill
      if (progress) progress->publish(y1);
    }
  } catch (...) {
    if (progress) progress->fail();
    throw;
  }
  source->close();
}

FrameWriter::FrameWriter(const OutputFormat& format, const std::filesystem::path& target,
                         const ImageReader& source, const WriteSettings& settings)
    : temp_(std::make_unique<TemporaryFile>(target)) {
  const PixelLayout& layout = source.layout();
  if (format.oiio_name == "png" && png_writer_handles(layout)) {
    png_level_ = settings.png_level;
    // The input's own text first, then how this file was made.
    const ImageHeader& in = source.header();
    png_.text = in.text;
    png_.text.insert(png_.text.end(), settings.metadata.begin(), settings.metadata.end());
    png_.icc = in.icc;
    png_.srgb = in.srgb;
    png_.gamma = in.gamma;
    png_.density_x = in.density_x, png_.density_y = in.density_y, png_.density_per_metre = in.density_per_metre;
    return;  // the parallel encoder, no OpenImageIO writer
  }
  // Channel names, sample types and carried attributes come from the input
  // as OpenImageIO sees it, so the module opens it too if it has not yet.
  const SinkRequest request{format.oiio_name, layout, source.alpha_added(), settings.png_level, settings.metadata};
  ImageSource& input = source.codec_source();
  std::string error;
  sink_ = image_codec().create_writer(request, input, error);
  if (!sink_) throw std::runtime_error("no " + format.label + " writer (" + error + ")");
}

FrameWriter::~FrameWriter() {
  sink_.reset();  // closes the file before the temporary file is removed
}

void FrameWriter::write(const PixelBuffer& image, RowProgress* progress) {
  const std::string where = temp_->target().string();
  if (!sink_) {
    try {
      write_png_parallel(image, temp_->path(), png_level_, png_, progress);
    } catch (const LocatedError& e) {
      // Name the target, not the hidden temporary file.
      std::string what = e.what();
      const std::string temp = temp_->path().string();
      if (what.rfind(temp, 0) == 0) what = where + what.substr(temp.size());
      throw LocatedError(what);
    }
    return;
  }
  std::string error;
  int written = 0;
  while (written < image.height()) {
    // Encode whatever is finished; wait for at least a few rows at a time.
    const int want = std::min(image.height(), written + 16);
    if (progress && !progress->wait_for(want)) throw LocatedError(where + ": error: the warp stopped");
    const int ready = progress ? std::min(image.height(), progress->rows()) : image.height();
    // Opened only once there is something to write: a warp that fails before
    // its first rows leaves not even a temporary file.
    if (written == 0 && !sink_->open(temp_->path().string(), error))
      throw LocatedError(where + ": error: cannot write (" + error + ")");
    if (!sink_->write_rows(written, ready, image.layout().type, image.row(written), image.row_bytes(), error))
      throw LocatedError(where + ": error: cannot write (" + error + ")");
    written = ready;
  }
  if (!sink_->close(error)) throw LocatedError(where + ": error: cannot write (" + error + ")");
}

}  // namespace deflect::warp
