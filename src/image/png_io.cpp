#include "image/png_io.h"

#include <png.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/located_error.h"
#include "image/srgb.h"

namespace deflect {
namespace {

// libpng reports errors by longjmp out of its calls. That is only safe when
// the jump skips no C++ destructors, so every libpng call that can fail lives
// in a small function below that owns nothing with a destructor, and the
// error text goes into a plain char buffer.
struct PngErrorSink {
  char message[256] = "unknown libpng error";
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* sink = static_cast<PngErrorSink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof sink->message, "%s", message);
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}  // warnings are not failures


struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

bool encode(png_structp png, png_infop info, std::FILE* file, png_uint_32 width, png_uint_32 height,
            png_bytepp rows, png_textp texts, int text_count) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // sRGB plus the matching gAMA/cHRM, for readers that predate the sRGB chunk.
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  if (text_count > 0) png_set_text(png, info, texts, text_count);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

bool is_ascii(const std::string& s) {
  for (char c : s) {
    if (static_cast<unsigned char>(c) >= 0x80) return false;
  }
  return true;
}

// PNG keywords: 1-79 Latin-1 characters without leading, trailing or double
// spaces. Restricted to printable ASCII here: our strings are UTF-8.
bool valid_keyword(const std::string& key) {
  if (key.empty() || key.size() > 79 || key.front() == ' ' || key.back() == ' ') return false;
  for (std::size_t i = 0; i < key.size(); ++i) {
    if (key[i] < 0x20 || key[i] > 0x7e) return false;
    if (key[i] == ' ' && i > 0 && key[i - 1] == ' ') return false;
  }
  return true;
}

struct HeaderInfo {
  png_uint_32 width = 0;
  png_uint_32 height = 0;
  int bit_depth = 0;
  int channels = 0;
  png_size_t row_bytes = 0;
  double gamma = 0;  // the file's declared encoding gamma, or 0 for sRGB
};

// Reads the header and asks libpng to deliver RGBA at 8 or 16 bits whatever
// the file holds.
bool decode_header(png_structp png, png_infop info, std::FILE* file, HeaderInfo* out) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_read_info(png, info);
  const int color = png_get_color_type(png, info);
  const bool has_trns = png_get_valid(png, info, PNG_INFO_tRNS) != 0;
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8) {
    png_set_expand_gray_1_2_4_to_8(png);
  }
  if (has_trns) png_set_tRNS_to_alpha(png);
  if ((color & PNG_COLOR_MASK_COLOR) == 0) png_set_gray_to_rgb(png);
  if ((color & PNG_COLOR_MASK_ALPHA) == 0 && !has_trns) {
    png_set_add_alpha(png, 0xffff, PNG_FILLER_AFTER);  // low byte used at 8 bits
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);

  int intent = 0;
  double gamma = 0;
  if (png_get_sRGB(png, info, &intent) == 0 && png_get_gAMA(png, info, &gamma) != 0) {
    out->gamma = gamma;
  }
  out->width = png_get_image_width(png, info);
  out->height = png_get_image_height(png, info);
  out->bit_depth = png_get_bit_depth(png, info);
  out->channels = png_get_channels(png, info);
  out->row_bytes = png_get_rowbytes(png, info);
  return true;
}

bool decode_rows(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

}  // namespace

void write_png(const Image& image, const std::filesystem::path& path,
               const std::map<std::string, std::string>& metadata) {
  // Everything that can be refused is checked before the file is created.
  std::vector<png_text> texts;
  for (const auto& [key, value] : metadata) {
    if (!valid_keyword(key)) fail_with_file(path, "invalid PNG metadata key '" + key + "'");
    if (value.find('\0') != std::string::npos)
      fail_with_file(path, "PNG metadata '" + key + "' contains NUL");
    png_text t{};
    // libpng copies the strings; its struct just is not const-correct.
    t.key = const_cast<png_charp>(key.c_str());
    t.text = const_cast<png_charp>(value.c_str());
    if (is_ascii(value)) {
      t.compression = PNG_TEXT_COMPRESSION_NONE;
      t.text_length = value.size();
    } else {
      t.compression = PNG_ITXT_COMPRESSION_NONE;  // tEXt is Latin-1; iTXt holds UTF-8
      t.itxt_length = value.size();
    }
    texts.push_back(t);
  }

  const auto w = static_cast<std::size_t>(image.width);
  std::vector<png_byte> pixels(image.pixel_count() * 4);
  for (std::size_t i = 0; i < image.pixel_count(); ++i) {
    for (std::size_t c = 0; c < 3; ++c) {
      const double v = image.rgba[i * 4 + c];
      pixels[i * 4 + c] = quantize_unorm8(srgb_encode(v));
    }
    pixels[i * 4 + 3] = quantize_unorm8(image.rgba[i * 4 + 3]);
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = pixels.data() + y * w * 4;

  FilePtr file(std::fopen(path.c_str(), "wb"));
  if (!file) {
    const int err = errno;
    fail_with_file(path, std::string("cannot create file (") + std::strerror(err) + ")");
  }

  PngErrorSink sink;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    fail_with_file(path, "cannot initialise libpng (out of memory)");
  }
  const bool ok = encode(png, info, file.get(), static_cast<png_uint_32>(image.width),
                         static_cast<png_uint_32>(image.height), rows.data(), texts.data(),
                         static_cast<int>(texts.size()));
  png_destroy_write_struct(&png, &info);
  if (!ok) fail_with_file(path, std::string("cannot write PNG: ") + sink.message);

  // Write errors (a full disk) may only show when buffers are flushed.
  const bool flushed = std::fflush(file.get()) == 0 && std::ferror(file.get()) == 0;
  const int flush_error = errno;
  const bool closed = std::fclose(file.release()) == 0;
  const int close_error = errno;
  if (!flushed || !closed) {
    fail_with_file(path, std::string("cannot write PNG (") +
                   std::strerror(!flushed ? flush_error : close_error) + ")");
  }
}

Image read_png(const std::filesystem::path& path) {
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) {
    const int err = errno;
    fail_with_file(path, std::string("cannot open PNG (") + std::strerror(err) + ")");
  }

  PngErrorSink sink;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &sink, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    fail_with_file(path, "cannot initialise libpng (out of memory)");
  }
  // Frees libpng's state on every exit, including the throws below.
  struct ReadGuard {
    png_structp* png;
    png_infop* info;
    ~ReadGuard() { png_destroy_read_struct(png, info, nullptr); }
  } guard{&png, &info};

  HeaderInfo header;
  if (!decode_header(png, info, file.get(), &header)) {
    fail_with_file(path, std::string("cannot read PNG: ") + sink.message);
  }
  if (header.channels != 4 || (header.bit_depth != 8 && header.bit_depth != 16)) {
    fail_with_file(path, "unexpected PNG layout after conversion");
  }
  std::vector<png_byte> data(header.row_bytes * header.height);
  std::vector<png_bytep> rows(header.height);
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = data.data() + y * header.row_bytes;
  if (!decode_rows(png, rows.data())) fail_with_file(path, std::string("cannot read PNG: ") + sink.message);

  Image image = Image::blank(static_cast<int>(header.width), static_cast<int>(header.height));
  const double max = header.bit_depth == 16 ? 65535.0 : 255.0;
  const auto to_linear = [&](double encoded) {
    return header.gamma > 0 ? std::pow(encoded, 1.0 / header.gamma) : srgb_decode(encoded);
  };
  for (std::size_t y = 0; y < header.height; ++y) {
    for (std::size_t x = 0; x < header.width; ++x) {
      for (std::size_t c = 0; c < 4; ++c) {
        const std::size_t i = x * 4 + c;
        const png_bytep row = rows[y];
        // 16-bit samples are big-endian in PNG.
        const double v =
            (header.bit_depth == 16 ? (row[2 * i] << 8) | row[2 * i + 1] : row[i]) / max;
        image.rgba[(y * header.width + x) * 4 + c] = static_cast<float>(c == 3 ? v : to_linear(v));
      }
    }
  }
  return image;
}

}  // namespace deflect
