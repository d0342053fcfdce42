#include "image/exr_io.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <exception>
#include <stdexcept>

#include "core/located_error.h"

namespace deflect {
namespace {

constexpr const char* kChannels[4] = {"R", "G", "B", "A"};
constexpr std::size_t kPixelStride = 4 * sizeof(float);


}  // namespace

void write_exr(const Image& image, const std::filesystem::path& path,
               const std::map<std::string, std::string>& metadata) {
  Imf::Header header(image.width, image.height);
  for (const char* name : kChannels) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
  header.compression() = Imf::ZIP_COMPRESSION;
  for (const auto& [key, value] : metadata) {
    // Overwriting e.g. "compression" with a string would corrupt the header.
    if (key.empty() || header.find(key) != header.end()) {
      fail_with_file(path, "invalid EXR metadata name '" + key + "'");
    }
    header.insert(key, Imf::StringAttribute(value));
  }

  const std::size_t row_stride = kPixelStride * static_cast<std::size_t>(image.width);
  Imf::FrameBuffer frame;
  for (std::size_t c = 0; c < 4; ++c) {
    frame.insert(kChannels[c], Imf::Slice::Make(Imf::FLOAT, image.rgba.data() + c,
                                                header.dataWindow(), kPixelStride, row_stride));
  }
  try {
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(frame);
    file.writePixels(image.height);
  } catch (const std::exception& e) {
    // Iex messages lack the path; the file is closed by the destructor.
    fail_with_file(path, std::string("cannot write EXR: ") + e.what());
  }
}

Image read_exr(const std::filesystem::path& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i window = file.header().dataWindow();
    Image image = Image::blank(window.max.x - window.min.x + 1, window.max.y - window.min.y + 1);
    const std::size_t row_stride = kPixelStride * static_cast<std::size_t>(image.width);
    Imf::FrameBuffer frame;
    for (std::size_t c = 0; c < 4; ++c) {
      // Make() offsets the base by the data window origin for us, which
      // plain pointer arithmetic could only do by leaving the buffer.
      frame.insert(kChannels[c],
                   Imf::Slice::Make(Imf::FLOAT, image.rgba.data() + c, window, kPixelStride,
                                    row_stride, 1, 1, c == 3 ? 1.0 : 0.0));
    }
    file.setFrameBuffer(frame);
    file.readPixels(window.min.y, window.max.y);
    return image;
  } catch (const std::exception& e) {
    fail_with_file(path, std::string("cannot read EXR: ") + e.what());
  }
}

}  // namespace deflect
