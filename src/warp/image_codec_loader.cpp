#include "warp/image_codec_loader.h"

#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace deflect::warp {
namespace {

// Next to the executable: an installed copy travels with its module. The
// build folder next: the test binaries live in build/tests, the module in build/.
std::vector<std::filesystem::path> candidates() {
  std::vector<std::filesystem::path> paths;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) paths.push_back(exe.parent_path() / kImageModuleName);
#ifdef DEFLECT_MODULE_DIR
  paths.push_back(std::filesystem::path(DEFLECT_MODULE_DIR) / kImageModuleName);
#endif
  return paths;
}

ImageCodec* load() {
  std::string why, searched;
  for (const auto& path : candidates()) {
    searched += (searched.empty() ? "" : " or ") + path.parent_path().string();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) continue;
    // RTLD_LOCAL: OpenImageIO's symbols stay out of the global namespace;
    // the module is never unloaded, as OpenImageIO keeps threads and caches.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* e = dlerror();
      why = e ? e : "dlopen failed";
      continue;
    }
    auto factory = reinterpret_cast<ImageCodecFactory>(dlsym(handle, kImageCodecFactory));
    if (!factory) {
      why = path.string() + " has no " + kImageCodecFactory;
      continue;
    }
    if (ImageCodec* codec = factory(kImageCodecVersion)) return codec;
    why = path.string() + " is from another version of deflect";
  }
  if (why.empty()) why = "not found in " + searched;
  throw std::runtime_error(std::string("cannot load the image module ") + kImageModuleName + " (" + why +
                           "): JPEG/TIFF/EXR need it");
}

}  // namespace

ImageCodec& image_codec() {
  // A failed load is retried on the next call rather than remembered, which
  // keeps the error and its message the same every time.
  static std::mutex mutex;
  static ImageCodec* codec = nullptr;
  const std::lock_guard lock(mutex);
  if (!codec) codec = load();
  return *codec;
}

}  // namespace deflect::warp
