// An input image for `deflect warp`: ImageReader opens it (a plain PNG's
// header through libpng, anything else through the OpenImageIO module, with
// the size limits checked on the header) and decodes every row, which for a
// plain PNG goes through libpng directly (png_reader). The extension is picked
// from the first bytes, as a user's file would be named.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "scene/json/input_error.h"
#include "scratch.h"
#include "warp/pixel_buffer.h"
#include "warp/warp_io.h"

namespace deflect::fuzz {
namespace {

bool starts_with(Input data, std::string_view magic) {
  return data.size() >= magic.size() && std::memcmp(data.data(), magic.data(), magic.size()) == 0;
}

const char* extension_for(Input data) {
  if (starts_with(data, "\x89PNG")) return ".png";
  if (starts_with(data, "\xff\xd8")) return ".jpg";
  if (starts_with(data, "II*") || starts_with(data, "MM\0*")) return ".tif";
  if (starts_with(data, "\x76\x2f\x31\x01")) return ".exr";
  return ".png";  // OpenImageIO tries its other readers when the named one refuses
}

}  // namespace

Outcome image(Input data) {
  const auto file = write_scratch(scratch_folder("image"), std::string("input") + extension_for(data), data);
  // `--border transparent` adds an alpha channel; odd-length inputs take that path.
  const bool add_alpha = data.size() % 2 == 1;
  try {
    warp::ImageReader reader(file, add_alpha, kMemoryBudget);
    warp::PixelBuffer pixels(reader.layout());
    reader.read(pixels);
    return Outcome::Accepted;
  } catch (const InputError&) {
    return Outcome::Refused;
  }
}

}  // namespace deflect::fuzz
