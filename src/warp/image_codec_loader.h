#pragma once
// Loads the OpenImageIO module (image_codec.h) on first use.
#include "warp/image_codec.h"

namespace deflect::warp {

inline constexpr const char* kImageModuleName = "libdeflect_oiio.so";

// The codec, loading the module the first time: next to the executable
// first, then in the build folder (where the tests find it). Throws
// std::runtime_error when it cannot be loaded. Thread-safe.
ImageCodec& image_codec();

}  // namespace deflect::warp
