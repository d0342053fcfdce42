#pragma once
// The sRGB transfer curve (IEC 61966-2-1), for 8-bit PNG output and input.
// Renders are linear; 8 bits are only enough when spent perceptually.
#include <cmath>
#include <cstdint>

namespace deflect {

inline double srgb_encode(double linear) {
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

inline double srgb_decode(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

// [0,1] -> 0..255, rounded to nearest; out-of-range values clamp and NaN
// becomes 0 so a few bad samples cannot wrap around to bright pixels.
inline std::uint8_t quantize_unorm8(double v) {
  if (!(v > 0.0)) return 0;
  if (v >= 1.0) return 255;
  return static_cast<std::uint8_t>(std::lround(v * 255.0));
}

}  // namespace deflect
