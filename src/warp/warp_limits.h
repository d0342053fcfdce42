#pragma once
// Sizes that come from outside (image headers, --frames) are checked against
// these before anything is allocated, so a hostile or mistaken header cannot
// ask for terabytes.
#include <cstddef>
#include <cstdint>

namespace deflect::warp {

inline constexpr int kMaxImageSide = 65536;
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{1} << 28;  // 268 megapixels
inline constexpr int kMaxChannels = 64;
// Memory (input plus output buffers) is bounded by --max-memory instead (scene/memory_limit.h).
inline constexpr int kMaxFrames = 10000;  // also keeps frame numbers at four digits
// Samples per axis of one output pixel for the supersampling filter.
inline constexpr int kMaxSupersample = 16;

}  // namespace deflect::warp
