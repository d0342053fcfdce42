#include "warp/png_reader.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

namespace deflect::warp {
namespace {

// libpng reports errors by longjmp. Everything the jump may cross lives in
// this plain struct, and the functions that call setjmp create no C++
// objects, so nothing is skipped or clobbered.
struct Decode {
  png_structp png = nullptr;
  png_infop info = nullptr;
  char message[256] = "";
};

void on_error(png_structp png, png_const_charp msg) {
  auto* d = static_cast<Decode*>(png_get_error_ptr(png));
  std::snprintf(d->message, sizeof d->message, "%s", msg);
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}  // e.g. unknown chunks: not our concern

// Grey, grey+alpha, RGB or RGBA, no tRNS, not interlaced: rows as libpng
// gives them are rows of samples.
bool plain_png(png_structp png, png_infop info) {
  const int type = png_get_color_type(png, info);
  return (type == PNG_COLOR_TYPE_GRAY || type == PNG_COLOR_TYPE_GRAY_ALPHA || type == PNG_COLOR_TYPE_RGB ||
          type == PNG_COLOR_TYPE_RGB_ALPHA) &&
         !png_get_valid(png, info, PNG_INFO_tRNS) && png_get_interlace_type(png, info) == PNG_INTERLACE_NONE;
}

// Reads the header; false when this path does not handle the file.
bool read_header(Decode& d, int file_channels, const PixelLayout& layout, bool& failed) {
  if (setjmp(png_jmpbuf(d.png))) {
    failed = true;
    return false;
  }
  png_read_info(d.png, d.info);
  const int depth = png_get_bit_depth(d.png, d.info);
  const int channels = png_get_channels(d.png, d.info);
  const bool plain = plain_png(d.png, d.info);
  const bool fits = (depth == 8 && layout.type == SampleType::U8) || (depth == 16 && layout.type == SampleType::U16);
  if (!plain || !fits || channels != file_channels ||
      png_get_image_width(d.png, d.info) != static_cast<png_uint_32>(layout.width) ||
      png_get_image_height(d.png, d.info) != static_cast<png_uint_32>(layout.height))
    return false;
  if (depth == 16) png_set_swap(d.png);  // PNG stores big-endian
  png_read_update_info(d.png, d.info);
  return true;
}

// What read_png_header learns, in plain fields that survive a longjmp.
struct HeaderInfo {
  png_uint_32 width = 0, height = 0;
  int depth = 0, type = 0, channels = 0;
  bool plain = false, srgb = false;
  png_bytep icc = nullptr;  // owned by libpng's info struct
  png_uint_32 icc_length = 0;
  png_textp text = nullptr;  // owned by libpng's info struct too
  int text_count = 0;
  png_uint_32 density_x = 0, density_y = 0;
  int density_unit = -1;  // -1: no pHYs chunk
  double gamma = 0;
};

bool read_info(Decode& d, HeaderInfo& h) {
  if (setjmp(png_jmpbuf(d.png))) return false;
  png_read_info(d.png, d.info);
  h.width = png_get_image_width(d.png, d.info);
  h.height = png_get_image_height(d.png, d.info);
  h.depth = png_get_bit_depth(d.png, d.info);
  h.type = png_get_color_type(d.png, d.info);
  h.channels = png_get_channels(d.png, d.info);
  h.plain = plain_png(d.png, d.info) && (h.depth == 8 || h.depth == 16);
  // OpenImageIO's rule: sRGB unless a gAMA chunk without an sRGB one says otherwise.
  int intent = 0;
  double gamma = 0.0;
  h.srgb = png_get_sRGB(d.png, d.info, &intent) || !(png_get_gAMA(d.png, d.info, &gamma) && gamma > 0.0);
  png_charp name = nullptr;
  int compression = 0;
  if (!png_get_iCCP(d.png, d.info, &name, &compression, &h.icc, &h.icc_length)) h.icc = nullptr;
  if (!h.srgb && gamma > 0) h.gamma = gamma;
  if (!png_get_text(d.png, d.info, &h.text, &h.text_count)) h.text = nullptr, h.text_count = 0;
  if (!png_get_pHYs(d.png, d.info, &h.density_x, &h.density_y, &h.density_unit)) h.density_unit = -1;
  return true;
}

std::string utf8_from_latin1(const std::string& latin1) {
  std::string out;
  for (const char ch : latin1) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x80) {
      out += ch;
    } else {
      out += static_cast<char>(0xc0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3f));
    }
  }
  return out;
}

// Decodes every row; false on a libpng error.
struct Rows {
  PixelBuffer* out;
  RowProgress* progress;
  int file_channels;
  png_bytep scratch;  // one file row, when the buffer has an extra channel
};

bool read_body(Decode& d, const Rows& r) {
  if (setjmp(png_jmpbuf(d.png))) return false;
  const int h = r.out->height(), w = r.out->width();
  const std::size_t sb = sample_bytes(r.out->layout().type);
  const std::size_t in_px = sb * static_cast<std::size_t>(r.file_channels);
  const std::size_t out_px = r.out->layout().pixel_bytes();
  for (int y = 0; y < h; ++y) {
    if (r.scratch) {
      png_read_row(d.png, r.scratch, nullptr);
      auto* dst = reinterpret_cast<png_bytep>(r.out->row(y));
      for (int x = 0; x < w; ++x)
        std::memcpy(dst + static_cast<std::size_t>(x) * out_px, r.scratch + static_cast<std::size_t>(x) * in_px,
                    in_px);
    } else {
      png_read_row(d.png, reinterpret_cast<png_bytep>(r.out->row(y)), nullptr);
    }
    // Publish in small steps so the warp can follow closely.
    if (r.progress && ((y + 1) % 32 == 0 || y + 1 == h)) {
      if (r.progress->failed()) return true;  // the warp gave up: stop quietly
      r.progress->publish(y + 1);
    }
  }
  png_read_end(d.png, nullptr);
  return true;
}

}  // namespace

namespace {

// Every row of the file decoded into one scratch row, expanded as
// OpenImageIO's reader expands it (palette, tRNS, low bit depths), every
// interlace pass: false at libpng's first error.
bool decodes_whole(Decode& d, png_bytep& row) {
  if (setjmp(png_jmpbuf(d.png))) return false;
  png_read_info(d.png, d.info);
  png_set_expand(d.png);
  const int passes = png_set_interlace_handling(d.png);
  png_read_update_info(d.png, d.info);
  row = static_cast<png_bytep>(png_malloc(d.png, png_get_rowbytes(d.png, d.info)));
  const png_uint_32 height = png_get_image_height(d.png, d.info);
  for (int pass = 0; pass < passes; ++pass)
    for (png_uint_32 y = 0; y < height; ++y) png_read_row(d.png, row, nullptr);
  png_read_end(d.png, nullptr);
  return true;
}

// A file open for reading with libpng's structures made for it, all released
// in one place. It never moves: libpng holds the address of its Decode.
class PngSource {
 public:
  explicit PngSource(const std::filesystem::path& path) : file_(std::fopen(path.c_str(), "rb")) {
    if (!file_) return;
    decode.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &decode, on_error, on_warning);
    decode.info = decode.png ? png_create_info_struct(decode.png) : nullptr;
    if (ready()) png_init_io(decode.png, file_);
  }
  ~PngSource() {
    png_destroy_read_struct(decode.png ? &decode.png : nullptr, decode.info ? &decode.info : nullptr, nullptr);
    if (file_) std::fclose(file_);
  }
  PngSource(const PngSource&) = delete;
  PngSource& operator=(const PngSource&) = delete;

  // The file opened and libpng is set up to read it.
  bool ready() const { return file_ && decode.png && decode.info; }
  std::FILE* file() const { return file_; }

  Decode decode;

 private:
  std::FILE* file_;
};

}  // namespace

std::optional<std::string> png_data_problem(const std::filesystem::path& path) {
  PngSource source(path);
  if (!source.ready()) return std::nullopt;  // OpenImageIO will say why
  Decode& d = source.decode;
  png_bytep row = nullptr;
  std::optional<std::string> problem;
  if (!decodes_whole(d, row)) {
    problem = d.message[0] ? d.message : "libpng cannot decode it";
    if (std::feof(source.file())) problem = "the file ends early; libpng says: " + *problem;
  }
  png_free(d.png, row);
  return problem;
}

bool read_png_header(const std::filesystem::path& path, ImageHeader& header, std::string& broken) {
  PngSource source(path);
  if (!source.ready()) return false;
  Decode& d = source.decode;
  png_byte signature[8] = {};
  bool ok = std::fread(signature, 1, sizeof signature, source.file()) == sizeof signature &&
            png_sig_cmp(signature, 0, sizeof signature) == 0;
  HeaderInfo h;
  if (ok) {
    png_set_sig_bytes(d.png, sizeof signature);
    if (!read_info(d, h)) {
      broken = d.message[0] ? d.message : "libpng cannot read its header";
      if (std::feof(source.file())) broken = "it ends inside its header; libpng says: " + broken;
    }
    ok = broken.empty() && h.plain;
  }
  if (ok) {
    header = ImageHeader{};
    header.width = static_cast<int>(h.width);
    header.height = static_cast<int>(h.height);
    header.channels = h.channels;
    header.alpha_channel = (h.type & PNG_COLOR_MASK_ALPHA) ? h.channels - 1 : -1;
    header.type = h.depth == 16 ? SampleType::U16 : SampleType::U8;
    header.png = true;
    if (h.icc) header.icc.assign(h.icc, h.icc + h.icc_length);
    header.srgb = h.srgb;
    header.gamma = h.gamma;
    // libpng gives every kind of text chunk as NUL-ended strings: iTXt in
    // UTF-8, tEXt and zTXt in Latin-1, which the writer's iTXt must not carry
    // as it is.
    for (int k = 0; k < h.text_count; ++k)
      if (h.text[k].key && carried_text_key(h.text[k].key)) {
        const std::string value = h.text[k].text ? h.text[k].text : "";
        header.text.emplace_back(h.text[k].key, h.text[k].compression < PNG_ITXT_COMPRESSION_NONE
                                                    ? utf8_from_latin1(value)
                                                    : value);
      }
    if (h.density_unit >= 0) {
      header.density_x = h.density_x, header.density_y = h.density_y;
      header.density_per_metre = h.density_unit == PNG_RESOLUTION_METER;
    }
  }
  return ok;
}

PngReadResult read_png_rows(const std::filesystem::path& path, int file_channels, PixelBuffer& out,
                            RowProgress* progress, std::string& error) {
  PngSource source(path);
  if (!source.ready()) return PngReadResult::NotApplicable;  // let OpenImageIO find the words for it
  Decode& d = source.decode;
  PngReadResult result = PngReadResult::NotApplicable;
  bool failed = false;
  if (read_header(d, file_channels, out.layout(), failed)) {
    std::vector<png_byte> scratch;
    if (out.channels() != file_channels)
      scratch.resize(sample_bytes(out.layout().type) * static_cast<std::size_t>(file_channels) *
                     static_cast<std::size_t>(out.width()));
    const Rows rows{&out, progress, file_channels, scratch.empty() ? nullptr : scratch.data()};
    result = read_body(d, rows) ? PngReadResult::Done : PngReadResult::Failed;
  } else if (failed) {
    result = PngReadResult::Failed;
  }
  if (result == PngReadResult::Failed) error = d.message;
  return result;
}

}  // namespace deflect::warp
