#include "image/image_writer.h"

#include <stdexcept>
#include <string>

#include "core/located_error.h"
#include "image/exr_io.h"
#include "image/png_io.h"
#include "image/temporary_file.h"
#include "scene/json/input_error.h"

namespace deflect {
namespace {


void check_shape(const Image& image, const std::filesystem::path& out) {
  if (image.width <= 0 || image.height <= 0) {
    fail_with_file(out, "cannot write an empty image (" + std::to_string(image.width) + "x" +
                  std::to_string(image.height) + ")");
  }
  if (image.rgba.size() != image.pixel_count() * 4) {
    fail_with_file(out, "image data has " + std::to_string(image.rgba.size()) + " floats, expected " +
                  std::to_string(image.pixel_count() * 4) + " for " + std::to_string(image.width) +
                  "x" + std::to_string(image.height) + " RGBA");
  }
}

}  // namespace

ImageFormat image_format_for(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".exr") return ImageFormat::Exr;
  fail_at({path.string()},
          ext.empty()
              ? std::string("output file has no extension (use .png or .exr)")
              : "unsupported output format '" + path.extension().string() + "' (use .png or .exr)");
}

void write_image_atomically(const Image& image, const std::filesystem::path& out,
                            const std::map<std::string, std::string>& metadata) {
  const ImageFormat format = image_format_for(out);
  check_shape(image, out);

  // Name the usual mistake plainly instead of "cannot create file".
  const std::filesystem::path folder = out.parent_path().empty() ? "." : out.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    fail_with_file(out, "cannot write image: folder '" + folder.string() +
                  (std::filesystem::exists(folder, ec) ? "' is not a folder" : "' does not exist"));
  }

  TemporaryFile temp(out);
  try {
    if (format == ImageFormat::Png) {
      write_png(image, temp.path(), metadata);
    } else {
      write_exr(image, temp.path(), metadata);
    }
  } catch (const LocatedError& e) {
    // The writers name the file they wrote, the hidden temporary one; the
    // user knows the file by the name they asked for.
    const std::string prefix = temp.path().string() + ": ";
    std::string message = e.what();
    if (message.rfind(prefix, 0) == 0) message.replace(0, prefix.size(), out.string() + ": ");
    throw LocatedError(message);
  }
  temp.commit();
}

}  // namespace deflect
