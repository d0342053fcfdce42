#include "mesh/mesh_texture.h"

#include <fmt/format.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <unistd.h>

#include "core/signal_cleanup.h"
#include "image/srgb.h"
#include "scene/memory_limit.h"
#include "warp/pixel_buffer.h"
#include "warp/warp_io.h"

namespace deflect {
namespace {

// The texel index for the (possibly out-of-range) index i of a side of n texels.
int wrap_index(int i, int n, Texture::Wrap wrap) {
  switch (wrap) {
    case Texture::Wrap::Clamp:
      return i < 0 ? 0 : i >= n ? n - 1 : i;
    case Texture::Wrap::Mirror: {
      const int period = 2 * n;
      int m = i % period;
      if (m < 0) m += period;
      return m < n ? m : period - 1 - m;
    }
    case Texture::Wrap::Repeat:
      break;
  }
  const int m = i % n;
  return m < 0 ? m + n : m;
}

// One texel coordinate: c in texture units (0..1 across the side) to the two
// neighbouring texel indices and the weight of the second.
struct Tap {
  int i0, i1;
  double w;
};

Tap tap(double c, int n, Texture::Wrap wrap) {
  // Far outside, any finite position keeps its place in the repeat; a NaN or
  // an infinity (a broken file's coordinates) takes the first texel.
  if (!std::isfinite(c)) return {0, 0, 0.0};
  const double x = c * n - 0.5;  // texel centres at integers
  double f = std::floor(x);
  double w = x - f;
  // Reduce huge coordinates to one period of the pattern (mirrored: two),
  // so the index fits an int; the wrap below does the rest.
  const double period = 2.0 * n;
  if (std::abs(f) > 1e9) f = std::fmod(f, period);
  const int i = static_cast<int>(f);
  return {wrap_index(i, n, wrap), wrap_index(i + 1, n, wrap), w};
}

Texture from_pixels(const warp::PixelBuffer& image) {
  Texture t;
  t.width = image.width();
  t.height = image.height();
  t.rgb.resize(static_cast<std::size_t>(t.width) * t.height * 3);
  const int channels = image.channels();
  // Grey (and grey + alpha) spreads to three channels; alpha is not a colour.
  const int colour_channels = channels >= 3 ? 3 : 1;
  std::array<float, 256> decode8{};
  for (int k = 0; k < 256; ++k) decode8[k] = static_cast<float>(srgb_decode(k / 255.0));
  for (int y = 0; y < t.height; ++y)
    for (int x = 0; x < t.width; ++x) {
      float* out = &t.rgb[(static_cast<std::size_t>(y) * t.width + x) * 3];
      for (int c = 0; c < 3; ++c) {
        const int from = colour_channels == 3 ? c : 0;
        switch (image.layout().type) {
          case warp::SampleType::U8:
            out[c] = decode8[image.pixel<std::uint8_t>(x, y)[from]];
            break;
          case warp::SampleType::U16:
            out[c] = static_cast<float>(srgb_decode(image.pixel<std::uint16_t>(x, y)[from] / 65535.0));
            break;
          case warp::SampleType::F32: {
            const float v = image.pixel<float>(x, y)[from];
            out[c] = std::isfinite(v) && v > 0 ? v : 0.0f;  // no negative or NaN colour
            break;
          }
          case warp::SampleType::F64: {  // 32-bit integers (as v / their maximum) and doubles
            const double v = image.pixel<double>(x, y)[from];
            // As for float: no negative or NaN colour, nor one float cannot hold (an infinity).
            out[c] = v > 0 && v <= std::numeric_limits<float>::max() ? static_cast<float>(v) : 0.0f;
            break;
          }
        }
      }
    }
  return t;
}

}  // namespace

Vec3 Texture::sample(double u, double v) const {
  const Tap tx = tap(u, width, wrap_u);
  const Tap ty = tap(1.0 - v, height, wrap_v);  // rows run down from the top, v up
  const auto texel = [&](int x, int y) {
    const float* p = &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
    return Vec3{{p[0], p[1], p[2]}};
  };
  const Vec3 top = texel(tx.i0, ty.i0) * (1 - tx.w) + texel(tx.i1, ty.i0) * tx.w;
  const Vec3 bottom = texel(tx.i0, ty.i1) * (1 - tx.w) + texel(tx.i1, ty.i1) * tx.w;
  return top * (1 - ty.w) + bottom * ty.w;
}

Texture read_texture_file(const std::filesystem::path& file, std::uint64_t max_memory) {
  try {
    // The header first: the decoded file and its texels must fit before either is allocated.
    warp::ImageReader reader(file, false, UINT64_MAX);
    const warp::PixelLayout& layout = reader.layout();
    const double bytes = static_cast<double>(layout.total_bytes()) + 3.0 * sizeof(float) * layout.width * layout.height;
    if (const std::string excess =
            memory_excess(bytes, max_memory, fmt::format("a texture of {} x {} texels", layout.width, layout.height));
        !excess.empty())
      throw std::runtime_error(excess);
    warp::PixelBuffer image(layout);
    reader.read(image);
    return from_pixels(image);
  } catch (const std::exception& e) {
    // The image reader's messages start with "<path>: error: "; the caller
    // names the texture, so keep only the reason.
    std::string what = e.what();
    const std::string prefix = file.string() + ": error: ";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    throw std::runtime_error(what);
  }
}

Texture read_texture_bytes(const void* data, std::size_t size, const std::string& format, std::uint64_t max_memory) {
  if (size == 0) throw std::runtime_error("the embedded texture is empty");
  // The image readers take files: the bytes go to a temporary file, named
  // with the format's extension (OpenImageIO picks its reader by it),
  // created exclusively (mkstemps: no other file is followed or replaced)
  // and removed however this ends.
  std::string ext;
  for (char c : format)
    if (std::isalnum(static_cast<unsigned char>(c))) ext += c;
  if (ext.empty()) ext = "png";
  std::string name = (std::filesystem::temp_directory_path() / ("deflect-texture-XXXXXX." + ext)).string();
  const int fd = ::mkstemps(name.data(), static_cast<int>(ext.size() + 1));
  if (fd < 0) throw std::runtime_error("cannot create a temporary file for the embedded texture");
  const RemovedOnSignal removed_on_signal(name);  // outlives `temp`: registered until the file is gone
  struct Removed {
    std::filesystem::path path;
    ~Removed() {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
  } temp{name};
  const auto* bytes = static_cast<const char*>(data);
  for (std::size_t done = 0; done < size;) {
    const ssize_t n = ::write(fd, bytes + done, size - done);
    if (n <= 0) {
      ::close(fd);
      throw std::runtime_error("cannot write the embedded texture to a temporary file");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) throw std::runtime_error("cannot write the embedded texture to a temporary file");
  return read_texture_file(temp.path, max_memory);  // its messages leave the temporary name out
}

Texture texture_from_rgba8(int width, int height, const std::uint8_t* rgba) {
  if (width <= 0 || height <= 0) throw std::runtime_error("the embedded texture has no texels");
  Texture t;
  t.width = width;
  t.height = height;
  t.rgb.resize(static_cast<std::size_t>(width) * height * 3);
  for (std::size_t k = 0; k < static_cast<std::size_t>(width) * height; ++k)
    for (int c = 0; c < 3; ++c) t.rgb[k * 3 + c] = static_cast<float>(srgb_decode(rgba[k * 4 + c] / 255.0));
  return t;
}

}  // namespace deflect
