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
// One buffer; a warp holds two (input and output). 4 GiB = 2^28 pixels of 8-bit RGBA x 4.
inline constexpr std::uint64_t kMaxImageBytes = std::uint64_t{1} << 32;
inline constexpr int kMaxFrames = 10000;  // also keeps frame numbers at four digits
// Samples per axis of one output pixel for the supersampling filter.
inline constexpr int kMaxSupersample = 16;

}  // namespace deflect::warp
