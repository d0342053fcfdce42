// The OpenImageIO side of image_codec.h, built as the module
// libdeflect_oiio.so: what warp_io.cpp did through OpenImageIO directly
// before the library was moved out of the binary's start-up.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "warp/image_codec.h"

namespace deflect::warp {
namespace {

// OpenImageIO's messages can span lines and end in one; keep them to a line.
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.empty() ? "unknown error" : s;
}

// A description less the lines deflect wrote into it (its provenance, in
// formats without free-form keys): those are written anew for each output.
std::string without_provenance(const std::string& description) {
  std::string kept, line;
  std::istringstream lines(description);
  while (std::getline(lines, line))
    if (line.rfind("deflect:", 0) != 0) kept += (kept.empty() ? "" : "\n") + line;
  while (!kept.empty() && (kept.back() == '\n' || kept.back() == ' ')) kept.pop_back();
  return kept;
}

OIIO::TypeDesc oiio_type(SampleType t) {
  switch (t) {
    case SampleType::U8: return OIIO::TypeDesc::UINT8;
    case SampleType::U16: return OIIO::TypeDesc::UINT16;
    case SampleType::F32: return OIIO::TypeDesc::FLOAT;
    case SampleType::F64: return OIIO::TypeDesc::DOUBLE;
  }
  return OIIO::TypeDesc::FLOAT;
}

// Types that float cannot hold exactly and double can: 32-bit integers and
// doubles. (64-bit integers stay float: double would not hold them either.)
bool needs_double(OIIO::TypeDesc t) {
  return t.basetype == OIIO::TypeDesc::UINT || t.basetype == OIIO::TypeDesc::INT ||
         t.basetype == OIIO::TypeDesc::DOUBLE;
}

// The in-memory type for a file: integers of 8 and 16 bits stay integers
// (only when every channel has that type), a file with any 32-bit integer or
// double channel becomes double, anything else float.
SampleType memory_type(const OIIO::ImageSpec& spec) {
  bool all_same = true;
  for (const auto& t : spec.channelformats) all_same = all_same && t == spec.format;
  if (all_same && spec.format == OIIO::TypeDesc::UINT8) return SampleType::U8;
  if (all_same && spec.format == OIIO::TypeDesc::UINT16) return SampleType::U16;
  for (int c = 0; c < spec.nchannels; ++c)
    if (needs_double(spec.channelformat(c))) return SampleType::F64;
  return SampleType::F32;
}

// OpenImageIO converts between two types neither of which is float through
// float, so a uint32 read as double kept float's 24 bits. Samples of double
// images are therefore moved in the file's own types, converted here: 32-bit
// integers to v / their maximum (OpenImageIO's own mapping of integers to
// float, so that 1 is opaque as in float images) and back, rounded to nearest
// and clamped to the type's range (NaN, which integers never give, as 0), and
// doubles as they are; other types, which float holds exactly, through
// OpenImageIO.
template <typename I>
double from_integer(const unsigned char* p) {
  I v;
  std::memcpy(&v, p, sizeof v);
  return static_cast<double>(v) / static_cast<double>(std::numeric_limits<I>::max());
}
template <typename I>
void to_integer(double v, unsigned char* p) {
  constexpr auto lo = static_cast<double>(std::numeric_limits<I>::min());
  constexpr auto hi = static_cast<double>(std::numeric_limits<I>::max());
  double s = v == v ? v * hi : 0.0;
  s += s < 0 ? -0.5 : 0.5;  // to nearest, halves away from zero (as OpenImageIO rounds)
  const I out = static_cast<I>(std::clamp(s, lo, hi));
  std::memcpy(p, &out, sizeof out);
}
double sample_to_double(OIIO::TypeDesc t, const unsigned char* p) {
  double v = 0;
  switch (t.basetype) {
    case OIIO::TypeDesc::UINT: return from_integer<std::uint32_t>(p);
    case OIIO::TypeDesc::INT: return from_integer<std::int32_t>(p);
    case OIIO::TypeDesc::DOUBLE: std::memcpy(&v, p, sizeof v); return v;
    default: OIIO::convert_pixel_values(t, p, OIIO::TypeDesc::DOUBLE, &v, 1); return v;
  }
}
void double_to_sample(double v, OIIO::TypeDesc t, unsigned char* p) {
  switch (t.basetype) {
    case OIIO::TypeDesc::UINT: to_integer<std::uint32_t>(v, p); return;
    case OIIO::TypeDesc::INT: to_integer<std::int32_t>(v, p); return;
    case OIIO::TypeDesc::DOUBLE: std::memcpy(p, &v, sizeof v); return;
    default: OIIO::convert_pixel_values(OIIO::TypeDesc::DOUBLE, &v, t, p, 1); return;
  }
}

// Where each channel lies in a pixel of a spec's own (per-channel) types.
struct NativeLayout {
  std::vector<OIIO::TypeDesc> types;
  std::vector<std::size_t> offsets;
  std::size_t pixel_bytes = 0;
  bool all_double = true;
  bool any_exact = false;  // a type that must not go through float
  explicit NativeLayout(const OIIO::ImageSpec& spec) {
    for (int c = 0; c < spec.nchannels; ++c) {
      const OIIO::TypeDesc t = spec.channelformat(c);
      types.push_back(t);
      offsets.push_back(pixel_bytes);
      pixel_bytes += t.size();
      all_double = all_double && t == OIIO::TypeDesc::DOUBLE;
      any_exact = any_exact || needs_double(t);
    }
  }
};

class OiioSource final : public ImageSource {
 public:
  OiioSource(std::unique_ptr<OIIO::ImageInput> input) : input_(std::move(input)), spec_(input_->spec()) {
    (void)input_->geterror();  // what opening left is a warning (it opened): rows start with a clean slate
    header_.width = spec_.width;
    header_.height = spec_.height;
    header_.channels = spec_.nchannels;
    header_.alpha_channel = spec_.alpha_channel;
    header_.type = memory_type(spec_);
    header_.deep = spec_.deep;
    header_.depth = spec_.depth;
    header_.png = std::string(input_->format_name()) == "png";
    bool wide = spec_.format.size() == 8;
    for (const auto& t : spec_.channelformats) wide = wide || t.size() == 8;
    wide_tiff_ = wide && std::string(input_->format_name()) == "tiff";
    const int rows = tiled()      ? spec_.tile_height
                     : wide_tiff_ ? spec_.get_int_attribute("tiff:RowsPerStrip", spec_.height)
                                  : 0;
    if (rows != 0) header_.strip_rows = std::clamp(rows, 1, std::max(1, spec_.height));
    if (const OIIO::ParamValue* icc = spec_.find_attribute("ICCProfile");
        icc && icc->type().basetype == OIIO::TypeDesc::UINT8) {
      const auto* bytes = static_cast<const unsigned char*>(icc->data());
      header_.icc.assign(bytes, bytes + icc->type().numelements() * static_cast<std::size_t>(icc->nvalues()));
    }
    header_.srgb = spec_.get_string_attribute("oiio:ColorSpace") == "sRGB";
    // For PNG output, which our own writer encodes: OpenImageIO's names for
    // the descriptive text, under PNG's keywords, and the resolution.
    for (const auto& [attribute, keyword] : {std::pair{"DocumentName", "Title"}, std::pair{"Artist", "Author"},
                                             std::pair{"ImageDescription", "Description"},
                                             std::pair{"Copyright", "Copyright"}}) {
      std::string value = spec_.get_string_attribute(attribute);
      if (std::string(attribute) == "ImageDescription") value = without_provenance(value);
      if (!value.empty()) header_.text.emplace_back(keyword, value);
    }
    const float x = spec_.get_float_attribute("XResolution"), y = spec_.get_float_attribute("YResolution", x);
    const std::string unit = spec_.get_string_attribute("ResolutionUnit");
    const double per_metre = unit == "in" || unit == "inch" ? 1.0 / 0.0254 : unit == "cm" ? 100.0 : 1.0;
    if (x > 0 && y > 0 && x * per_metre < 4e9 && y * per_metre < 4e9) {
      header_.density_x = static_cast<std::uint32_t>(std::lround(x * per_metre));
      header_.density_y = static_cast<std::uint32_t>(std::lround(y * per_metre));
      header_.density_per_metre = per_metre != 1.0;
    }
  }

  const ImageHeader& header() const override { return header_; }
  bool tiled() const { return spec_.tile_width > 0; }
  bool wide_tiff() const { return wide_tiff_; }
  // A TIFF whose alpha is associated (premultiplied, ExtraSamples = 1):
  // OpenImageIO marks only unassociated alpha when it keeps it as stored.
  bool associated_tiff_alpha() const {
    return std::string(input_->format_name()) == "tiff" && spec_.alpha_channel >= 0 &&
           spec_.get_int_attribute("oiio:UnassociatedAlpha", 0) == 0;
  }
  // As in the file; read by writers while the decoder runs, never changed.
  const OIIO::ImageSpec& spec() const { return spec_; }

  bool read_rows(int y0, int y1, SampleType type, std::byte* data, std::size_t pixel_stride, std::size_t row_stride,
                 std::string& error) override {
    if (type != SampleType::F64 || native_.all_double)
      return read_as(y0, y1, oiio_type(type), data, static_cast<OIIO::stride_t>(pixel_stride),
                     static_cast<OIIO::stride_t>(row_stride), error);
    // A double image with other types in it: read as the file has them (so
    // no conversion through float), then converted here.
    const std::size_t native_row = native_.pixel_bytes * static_cast<std::size_t>(spec_.width);
    scratch_.resize(native_row * static_cast<std::size_t>(y1 - y0));
    if (!read_as(y0, y1, OIIO::TypeDesc::UNKNOWN, reinterpret_cast<std::byte*>(scratch_.data()),
                 static_cast<OIIO::stride_t>(native_.pixel_bytes), static_cast<OIIO::stride_t>(native_row), error))
      return false;
    for (int y = 0; y < y1 - y0; ++y)
      for (int x = 0; x < spec_.width; ++x) {
        const unsigned char* in = scratch_.data() + static_cast<std::size_t>(y) * native_row +
                                  static_cast<std::size_t>(x) * native_.pixel_bytes;
        std::byte* out = data + static_cast<std::size_t>(y) * row_stride + static_cast<std::size_t>(x) * pixel_stride;
        for (std::size_t c = 0; c < native_.types.size(); ++c) {
          const double v = sample_to_double(native_.types[c], in + native_.offsets[c]);
          std::memcpy(out + c * sizeof v, &v, sizeof v);
        }
      }
    return true;
  }
  void close() override { input_->close(); }

 private:
  // Rows [y0, y1) as `format` (UNKNOWN: the file's own types, packed).
  bool read_as(int y0, int y1, OIIO::TypeDesc format, std::byte* data, OIIO::stride_t xs, OIIO::stride_t ys,
               std::string& error) {
    // Tiled files by tiles (whole rows of them: header_.strip_rows): their
    // scanlines divide by zero in OpenImageIO 2.4 (SIGFPE, for any tiled TIFF or EXR).
    const bool read =
        tiled() ? input_->read_tiles(0, 0, spec_.x, spec_.x + spec_.width, spec_.y + y0, spec_.y + y1, spec_.z,
                                     spec_.z + std::max(1, spec_.depth), 0, spec_.nchannels, format, data, xs, ys,
                                     OIIO::AutoStride)
                : input_->read_scanlines(0, 0, spec_.y + y0, spec_.y + y1, spec_.z, 0, spec_.nchannels, format, data,
                                         xs, ys);
    // A reader can succeed and still leave a message: libjpeg's "Premature
    // end of JPEG file" (a cut file, its missing rows filled with grey) is a
    // warning to it. Those rows are not the file's, so that fails the read;
    // other warnings (a camera's "extraneous bytes before marker") do not.
    const std::string message = input_->geterror();
    const bool data_missing = message.find("Premature end") != std::string::npos ||
                              message.find("premature end") != std::string::npos;
    if (read && !data_missing) return true;  // other warnings ("extraneous bytes") decode every pixel
    error = one_line(message);
    return false;
  }

  std::unique_ptr<OIIO::ImageInput> input_;
  OIIO::ImageSpec spec_;
  NativeLayout native_{spec_};
  ImageHeader header_;
  bool wide_tiff_ = false;  // a TIFF of 64-bit samples
  std::vector<unsigned char> scratch_;  // one read's rows in the file's types (a double image of mixed types)
};

// The output spec: the file's own type where the format can hold it (8 and
// 16 bits stay, half stays half; PNG has no float, so 16-bit then, JPEG only
// 8 bits), the input's channel names and carried attributes, and the metadata.
OIIO::ImageSpec output_spec(const SinkRequest& r, const OIIO::ImageSpec& in, bool associated_tiff_alpha) {
  const PixelLayout& layout = r.layout;
  OIIO::TypeDesc type = oiio_type(layout.type);
  std::vector<OIIO::TypeDesc> channel_types;
  if (layout.type == SampleType::F32 || layout.type == SampleType::F64) {
    type = in.format;
    channel_types = in.channelformats;
    if (r.format == "png") type = OIIO::TypeDesc::UINT16, channel_types.clear();
  }
  if (r.format == "openexr" && layout.type == SampleType::U8) type = OIIO::TypeDesc::HALF;
  if (r.format == "openexr" && layout.type == SampleType::U16) type = OIIO::TypeDesc::FLOAT;
  if (r.format == "jpeg") type = OIIO::TypeDesc::UINT8, channel_types.clear();

  OIIO::ImageSpec spec(layout.width, layout.height, layout.channels, type);
  spec.channelnames = in.channelnames;
  spec.channelnames.resize(static_cast<std::size_t>(in.nchannels));
  spec.alpha_channel = in.alpha_channel;
  if (r.alpha_added) {
    spec.channelnames.push_back("A");
    spec.alpha_channel = layout.channels - 1;
    if (!channel_types.empty()) channel_types.push_back(in.format);
  }
  spec.channelformats = channel_types;
  // Colour space and resolution survive; codec settings of the input do not.
  for (const char* key : {"oiio:ColorSpace", "ICCProfile", "Orientation", "XResolution", "YResolution", "PixelAspectRatio",
                          "ResolutionUnit", "Copyright", "Artist", "ImageDescription", "DateTime"})
    if (const OIIO::ParamValue* p = in.find_attribute(key)) {
      // OpenImageIO 2.4's JPEG writer asserts on empty strings (IPTC): skip them.
      if (p->type() == OIIO::TypeDesc::STRING && p->get_string().empty()) continue;
      if (std::string(key) == "ImageDescription") {  // an earlier run's provenance is not this file's
        if (const std::string kept = without_provenance(p->get_string()); !kept.empty())
          spec.attribute(key, kept);
        continue;
      }
      spec.attribute(key, p->type(), p->data());
    }
  // The TIFF and EXR writers stamp the time of the run where the spec has no
  // DateTime, so the same warp gave different bytes each second. A DateTime
  // of no type keeps the stamp away and is itself not written.
  if (!spec.find_attribute("DateTime")) spec.attribute("DateTime", OIIO::TypeDesc::UNKNOWN, nullptr);
  // The values are written as they were read, and labelled straight, except
  // TIFF to TIFF, which keeps the file's own association (ExtraSamples 1 or
  // 2): an associated alpha was labelled unassociated with the same numbers.
  spec.attribute("oiio:UnassociatedAlpha", r.format == "tiff" && associated_tiff_alpha ? 0 : 1);
  // OpenImageIO writes half TIFF as float unless told: keep the file's own type.
  if (r.format == "tiff") spec.attribute("tiff:half", 1);
  for (const auto& [key, value] : r.metadata) spec.attribute(key, value);
  // TIFF and JPEG writers keep only the attributes their formats define, so the
  // deflect:* keys go into the image description there, one "key: value" a line.
  // The input's own description stays in front of them.
  if (r.format != "png" && r.format != "openexr") {
    std::string description = without_provenance(in.get_string_attribute("ImageDescription"));
    if (!description.empty()) description += "\n";
    for (const auto& [key, value] : r.metadata)
      if (key.rfind("deflect:", 0) == 0) description += key + ": " + value + "\n";
    if (!description.empty()) spec.attribute("ImageDescription", description);
  }
  if (r.format == "png") {
    spec.attribute("png:compressionLevel", r.png_level);
    // The "sub" filter alone: adaptive filter selection costs more time than
    // it saves space at low zlib levels.
    spec.attribute("png:filter", 0x10);
  }
  return spec;
}

class OiioSink final : public ImageSink {
 public:
  OiioSink(std::unique_ptr<OIIO::ImageOutput> output, OIIO::ImageSpec spec)
      : output_(std::move(output)), spec_(std::move(spec)) {}
  ~OiioSink() override {
    if (open_) output_->close();
  }

  bool open(const std::string& path, std::string& error) override {
    open_ = output_->open(path, spec_);
    if (!open_) error = one_line(output_->geterror());
    return open_;
  }
  bool write_rows(int y0, int y1, SampleType type, const std::byte* data, std::size_t row_stride,
                  std::string& error) override {
    // A double image goes to types float holds exactly (8/16-bit, half,
    // float) through OpenImageIO; to 32-bit integers (through float, they
    // lost digits) converted here into the writer's own types, as its spec
    // says once open.
    const NativeLayout native(output_->spec());
    const bool convert_here = type == SampleType::F64 && native.any_exact && !native.all_double;
    if (!convert_here) {
      if (output_->write_scanlines(y0, y1, 0, oiio_type(type), data, OIIO::AutoStride,
                                   static_cast<OIIO::stride_t>(row_stride)))
        return true;
      error = one_line(output_->geterror());
      return false;
    }
    const std::size_t width = static_cast<std::size_t>(output_->spec().width), native_row = native.pixel_bytes * width;
    std::vector<unsigned char> rows(native_row * static_cast<std::size_t>(y1 - y0));
    for (int y = 0; y < y1 - y0; ++y)
      for (std::size_t x = 0; x < width; ++x) {
        const std::byte* in = data + static_cast<std::size_t>(y) * row_stride + x * native.types.size() * sizeof(double);
        unsigned char* out = rows.data() + static_cast<std::size_t>(y) * native_row + x * native.pixel_bytes;
        for (std::size_t c = 0; c < native.types.size(); ++c) {
          double v;
          std::memcpy(&v, in + c * sizeof v, sizeof v);
          double_to_sample(v, native.types[c], out + native.offsets[c]);
        }
      }
    if (output_->write_scanlines(y0, y1, 0, OIIO::TypeDesc::UNKNOWN, rows.data(), OIIO::AutoStride,
                                 static_cast<OIIO::stride_t>(native_row)))
      return true;
    error = one_line(output_->geterror());
    return false;
  }
  bool close(std::string& error) override {
    open_ = false;
    if (output_->close()) return true;
    error = one_line(output_->geterror());
    return false;
  }

 private:
  std::unique_ptr<OIIO::ImageOutput> output_;
  OIIO::ImageSpec spec_;
  bool open_ = false;
};

class OiioCodec final : public ImageCodec {
 public:
  // OpenImageIO 2.4 as packaged prints its debug notes unless told not to;
  // the EXR writer's note on the typeless DateTime (output_spec) is one.
  // They are not for deflect's users: off, unless OPENIMAGEIO_DEBUG asks.
  OiioCodec() {
    if (!std::getenv("OPENIMAGEIO_DEBUG")) OIIO::attribute("debug", 0);
  }

  std::unique_ptr<ImageSource> open(const std::string& path, std::string& error) override {
    // Keep straight alpha straight: by default OpenImageIO premultiplies on
    // read and divides again on write, which is lossy for 8-bit values.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto input = OIIO::ImageInput::open(path, &config);
    if (!input) {
      error = one_line(OIIO::geterror());
      return nullptr;
    }
    auto source = std::make_unique<OiioSource>(std::move(input));
    if (source->wide_tiff() && source->tiled()) {
      error = "a tiled TIFF of 64-bit samples, which OpenImageIO 2.4 reads as zeros";
      return nullptr;
    }
    if (source->wide_tiff() && source->header().height < 2) {
      error = "a TIFF of 64-bit samples with only one row, which OpenImageIO 2.4 reads as zeros";
      return nullptr;
    }
    return source;
  }

  std::unique_ptr<ImageSink> create_writer(const SinkRequest& request, const ImageSource& source,
                                           std::string& error) override {
    auto output = OIIO::ImageOutput::create(request.format);
    if (!output) {
      error = one_line(OIIO::geterror());
      return nullptr;
    }
    const auto& in = static_cast<const OiioSource&>(source);
    return std::make_unique<OiioSink>(std::move(output),
                                      output_spec(request, in.spec(), in.associated_tiff_alpha()));
  }
};

}  // namespace
}  // namespace deflect::warp

extern "C" __attribute__((visibility("default"))) deflect::warp::ImageCodec* deflect_image_codec(int version) {
  static deflect::warp::OiioCodec codec;
  return version == deflect::warp::kImageCodecVersion ? &codec : nullptr;
}
