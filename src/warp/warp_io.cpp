#include "warp/warp_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <stdexcept>

#include "scene/json/input_error.h"
#include "scene/memory_limit.h"
#include "warp/png_reader.h"
#include "warp/png_writer.h"
#include "warp/warp_limits.h"

namespace deflect::warp {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// OpenImageIO's messages can span lines and end in one; keep them to a line.
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.empty() ? "unknown error" : s;
}

[[noreturn]] void fail_file(const std::filesystem::path& path, const std::string& message) {
  throw InputError(path.string() + ": error: " + message);
}

OIIO::TypeDesc oiio_type(SampleType t) {
  switch (t) {
    case SampleType::U8: return OIIO::TypeDesc::UINT8;
    case SampleType::U16: return OIIO::TypeDesc::UINT16;
    case SampleType::F32: return OIIO::TypeDesc::FLOAT;
  }
  return OIIO::TypeDesc::FLOAT;
}

// The in-memory type for a file: integers of 8 and 16 bits stay integers
// (only when every channel has that type), anything else becomes float.
SampleType memory_type(const OIIO::ImageSpec& spec) {
  bool all_same = true;
  for (const auto& t : spec.channelformats) all_same = all_same && t == spec.format;
  if (all_same && spec.format == OIIO::TypeDesc::UINT8) return SampleType::U8;
  if (all_same && spec.format == OIIO::TypeDesc::UINT16) return SampleType::U16;
  return SampleType::F32;
}

}  // namespace

std::optional<OutputFormat> output_format_for(const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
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
  // Keep straight alpha straight: by default OpenImageIO premultiplies on
  // read and divides again on write, which is lossy for 8-bit values.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  input_ = OIIO::ImageInput::open(path.string(), &config);
  if (!input_) fail_file(path, "cannot read the image (" + one_line(OIIO::geterror()) + ")");
  spec_ = input_->spec();
  if (spec_.deep) fail_file(path, "deep images are not supported");
  if (spec_.depth > 1) fail_file(path, "volume images (depth > 1) are not supported");
  if (spec_.width < 1 || spec_.height < 1 || spec_.width > kMaxImageSide || spec_.height > kMaxImageSide)
    fail_file(path, fmt::format("{}x{} pixels: each side must lie in 1..{}", spec_.width, spec_.height,
                                kMaxImageSide));
  const auto pixels = static_cast<std::int64_t>(spec_.width) * spec_.height;
  if (pixels > kMaxImagePixels)
    fail_file(path, fmt::format("{}x{} pixels exceeds the limit of {} pixels", spec_.width, spec_.height,
                                kMaxImagePixels));
  if (spec_.nchannels < 1 || spec_.nchannels > kMaxChannels)
    fail_file(path, fmt::format("{} channels: must lie in 1..{}", spec_.nchannels, kMaxChannels));

  alpha_added_ = add_alpha && spec_.alpha_channel < 0;
  layout_ = {spec_.width, spec_.height, spec_.nchannels + (alpha_added_ ? 1 : 0), memory_type(spec_)};
  if (alpha_added_ && layout_.channels > kMaxChannels)
    fail_file(path, fmt::format("{} channels plus alpha exceeds the limit of {}", spec_.nchannels, kMaxChannels));
  // The warp holds the input and the output in memory at once.
  const double bytes = 2.0 * static_cast<double>(layout_.total_bytes());
  if (const std::string excess =
          memory_excess(bytes, max_memory,
                        fmt::format("warping {}x{} pixels of {} {} channels (input and output)", spec_.width,
                                    spec_.height, layout_.channels, sample_type_name(layout_.type)));
      !excess.empty())
    fail_file(path, excess);
}

ImageReader::~ImageReader() = default;

namespace {

// Sets the last channel of rows [y0, y1) to the type's maximum (opaque).
void fill_alpha(PixelBuffer& out, int y0, int y1) {
  const std::size_t px = out.layout().pixel_bytes(), sb = sample_bytes(out.layout().type);
  std::byte opaque[4];
  const std::uint8_t a8 = 255;
  const std::uint16_t a16 = 65535;
  const float af = 1.0f;
  std::memcpy(opaque,
              out.layout().type == SampleType::U8    ? static_cast<const void*>(&a8)
              : out.layout().type == SampleType::U16 ? static_cast<const void*>(&a16)
                                                     : static_cast<const void*>(&af),
              sb);
  for (int r = y0; r < y1; ++r)
    for (std::byte* p = out.row(r) + px - sb; p < out.row(r) + out.row_bytes(); p += px) std::memcpy(p, opaque, sb);
}

}  // namespace

void ImageReader::read(PixelBuffer& out, RowProgress* progress) {
  if (!(out.layout() == layout_)) throw std::invalid_argument("ImageReader::read: buffer layout differs");
  if (std::string(input_->format_name()) == "png") {
    // The alpha goes in first: rows are published as soon as they are decoded.
    if (alpha_added_) fill_alpha(out, 0, layout_.height);
    std::string error;
    switch (read_png_rows(path_, spec_.nchannels, out, progress, error)) {
      case PngReadResult::Done:
        input_->close();
        return;
      case PngReadResult::Failed:
        if (progress) progress->fail();
        fail_file(path_, "cannot decode the image (" + error + ")");
      case PngReadResult::NotApplicable:
        break;  // OpenImageIO below
    }
  }
  // Small chunks keep the warp close behind the decoder.
  constexpr int kChunk = 32;
  const std::size_t px = layout_.pixel_bytes();
  try {
    for (int y = 0; y < layout_.height; y += kChunk) {
      if (progress && progress->failed()) return;  // the warp gave up: stop decoding
      const int y1 = std::min(layout_.height, y + kChunk);
      const bool ok = input_->read_scanlines(0, 0, spec_.y + y, spec_.y + y1, spec_.z, 0, spec_.nchannels,
                                             oiio_type(layout_.type), out.row(y), static_cast<OIIO::stride_t>(px),
                                             static_cast<OIIO::stride_t>(out.row_bytes()));
      if (!ok) fail_file(path_, "cannot decode the image (" + one_line(input_->geterror()) + ")");
      if (alpha_added_) fill_alpha(out, y, y1);  // the slot the file did not fill
      if (progress) progress->publish(y1);
    }
  } catch (...) {
    if (progress) progress->fail();
    throw;
  }
  input_->close();
}

FrameWriter::FrameWriter(const OutputFormat& format, const std::filesystem::path& target,
                         const ImageReader& source, const WriteSettings& settings)
    : temp_(std::make_unique<TemporaryFile>(target)) {
  const PixelLayout& layout = source.layout();
  const OIIO::ImageSpec& in = source.spec();
  // The file's own type where the format can hold it: 8 and 16 bits stay,
  // half stays half; PNG has no float (16-bit then), JPEG only 8 bits.
  OIIO::TypeDesc type = oiio_type(layout.type);
  std::vector<OIIO::TypeDesc> channel_types;
  if (layout.type == SampleType::F32) {
    type = in.format;
    channel_types = in.channelformats;
    if (format.oiio_name == "png") type = OIIO::TypeDesc::UINT16, channel_types.clear();
  }
  if (format.oiio_name == "openexr" && layout.type == SampleType::U8) type = OIIO::TypeDesc::HALF;
  if (format.oiio_name == "openexr" && layout.type == SampleType::U16) type = OIIO::TypeDesc::FLOAT;
  if (format.oiio_name == "jpeg") type = OIIO::TypeDesc::UINT8, channel_types.clear();

  spec_ = OIIO::ImageSpec(layout.width, layout.height, layout.channels, type);
  spec_.channelnames = in.channelnames;
  spec_.channelnames.resize(static_cast<std::size_t>(in.nchannels));
  spec_.alpha_channel = in.alpha_channel;
  if (source.alpha_added()) {
    spec_.channelnames.push_back("A");
    spec_.alpha_channel = layout.channels - 1;
    if (!channel_types.empty()) channel_types.push_back(in.format);
  }
  spec_.channelformats = channel_types;
  // Colour space and resolution survive; codec settings of the input do not.
  for (const char* key : {"oiio:ColorSpace", "ICCProfile", "Orientation", "XResolution", "YResolution",
                          "ResolutionUnit", "Copyright", "Artist", "ImageDescription"})
    if (const OIIO::ParamValue* p = in.find_attribute(key)) {
      // OpenImageIO 2.4's JPEG writer asserts on empty strings (IPTC): skip them.
      if (p->type() == OIIO::TypeDesc::STRING && p->get_string().empty()) continue;
      spec_.attribute(key, p->type(), p->data());
    }
  spec_.attribute("oiio:UnassociatedAlpha", 1);  // the values are written as they were read
  for (const auto& [key, value] : settings.metadata) spec_.attribute(key, value);
  // TIFF and JPEG writers keep only the attributes their formats define, so the
  // deflect:* keys go into the image description there, one "key: value" a line.
  if (format.oiio_name != "png" && format.oiio_name != "openexr") {
    std::string description;
    for (const auto& [key, value] : settings.metadata)
      if (key.rfind("deflect:", 0) == 0) description += key + ": " + value + "\n";
    if (!description.empty()) spec_.attribute("ImageDescription", description);
  }
  if (format.oiio_name == "png") {
    spec_.attribute("png:compressionLevel", settings.png_level);
    // The "sub" filter alone: adaptive filter selection costs more time than
    // it saves space at low zlib levels.
    spec_.attribute("png:filter", 0x10);
  }
  if (format.oiio_name == "png" && png_writer_handles(layout)) {
    png_level_ = settings.png_level;
    png_.text = settings.metadata;
    if (const OIIO::ParamValue* icc = in.find_attribute("ICCProfile"); icc && icc->type().basetype == OIIO::TypeDesc::UINT8) {
      const auto* bytes = static_cast<const unsigned char*>(icc->data());
      png_.icc.assign(bytes, bytes + icc->type().numelements() * static_cast<std::size_t>(icc->nvalues()));
    }
    png_.srgb = in.get_string_attribute("oiio:ColorSpace") == "sRGB";
    return;  // the parallel encoder, no OpenImageIO writer
  }
  output_ = OIIO::ImageOutput::create(format.oiio_name);
  if (!output_) throw std::runtime_error("no " + format.label + " writer (" + one_line(OIIO::geterror()) + ")");
}

FrameWriter::~FrameWriter() {
  if (output_) output_->close();  // before the temporary file is removed
}

void FrameWriter::write(const PixelBuffer& image, RowProgress* progress) {
  const std::string where = temp_->target().string();
  if (!output_) {
    try {
      write_png_parallel(image, temp_->path(), png_level_, png_, progress);
    } catch (const std::runtime_error& e) {
      // Name the target, not the hidden temporary file.
      std::string what = e.what();
      const std::string temp = temp_->path().string();
      if (what.rfind(temp, 0) == 0) what = where + what.substr(temp.size());
      throw std::runtime_error(what);
    }
    return;
  }
  const OIIO::TypeDesc type = oiio_type(image.layout().type);
  int written = 0;
  while (written < image.height()) {
    // Encode whatever is finished; wait for at least a few rows at a time.
    const int want = std::min(image.height(), written + 16);
    if (progress && !progress->wait_for(want)) throw std::runtime_error(where + ": error: the warp stopped");
    const int ready = progress ? std::min(image.height(), progress->rows()) : image.height();
    // Opened only once there is something to write: a warp that fails before
    // its first rows leaves not even a temporary file.
    if (written == 0 && !output_->open(temp_->path().string(), spec_))
      throw std::runtime_error(where + ": error: cannot write (" + one_line(output_->geterror()) + ")");
    if (!output_->write_scanlines(written, ready, 0, type, image.row(written), OIIO::AutoStride,
                                  static_cast<OIIO::stride_t>(image.row_bytes())))
      throw std::runtime_error(where + ": error: cannot write (" + one_line(output_->geterror()) + ")");
    written = ready;
  }
  if (!output_->close())
    throw std::runtime_error(where + ": error: cannot write (" + one_line(output_->geterror()) + ")");
}

}  // namespace deflect::warp
