#pragma once
// Reconstruction filters over a PixelBuffer, in the warp's pixel convention:
// the caller passes positions already shifted by -1/2, so pixel (i, j) sits at
// integer (i, j) here. Samples accumulate in float (exact for 8- and 16-bit
// values), or in double for double images (their 32-bit integers and doubles
// would lose digits in float), one add per tap and channel; the result is
// rounded once, on store.
//
// Templated on the sample type and, for the common 1-4 channels, on the
// channel count, so the per-channel loops unroll (kChannels == 0: any count).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "warp/pixel_buffer.h"
#include "warp/warp_limits.h"
#include "warp/warp_options.h"

namespace deflect::warp {

template <typename T>
struct SampleTraits;
template <>
struct SampleTraits<std::uint8_t> {
  static constexpr float kMax = 255.0f;
};
template <>
struct SampleTraits<std::uint16_t> {
  static constexpr float kMax = 65535.0f;
};
template <>
struct SampleTraits<float> {
  static constexpr float kMax = 1.0f;  // the value of an opaque alpha
};
template <>
struct SampleTraits<double> {
  static constexpr double kMax = 1.0;  // as for float: integers are held as v / their maximum
};

// What weights and sums of samples of type T are computed in.
template <typename T>
using Accumulator = std::conditional_t<std::is_same_v<T, double>, double, float>;

// Integers: round to nearest and clamp (bicubic overshoots); float and
// double: as is (a double image's integers are rounded and clamped to their
// own type when written).
template <typename T>
inline T store_sample(Accumulator<T> v) {
  if constexpr (std::is_floating_point_v<T>) {
    return v;
  } else {
    v = std::clamp(v + 0.5f, 0.0f, SampleTraits<T>::kMax);
    return static_cast<T>(v);
  }
}

// Catmull-Rom weights for the taps at -1, 0, 1, 2 around a position with
// fraction t; at t = 0 they are exactly (0, 1, 0, 0).
template <typename A>
inline void cubic_weights(A t, A w[4]) {
  const A t2 = t * t, t3 = t2 * t;
  w[0] = A(-0.5) * t3 + t2 - A(0.5) * t;
  w[1] = A(1.5) * t3 - A(2.5) * t2 + A(1);
  w[2] = A(-1.5) * t3 + A(2) * t2 + A(0.5) * t;
  w[3] = A(0.5) * t3 - A(0.5) * t2;
}

#if defined(__SSE2__)
inline constexpr bool kHaveSse2 = true;
// One 8-bit RGBA pixel from its four taps (p0: the top pair, p1: the bottom
// pair), as a + f (b - a) in float per channel, rounded to nearest.
inline void bilinear_u8x4(const std::uint8_t* p0, const std::uint8_t* p1, float fx, float fy, std::uint8_t* dst) {
  const __m128i zero = _mm_setzero_si128();
  auto load = [&](const std::uint8_t* p) {
    int v;
    std::memcpy(&v, p, 4);
    const __m128i b = _mm_unpacklo_epi8(_mm_cvtsi32_si128(v), zero);
    return _mm_cvtepi32_ps(_mm_unpacklo_epi16(b, zero));
  };
  const __m128 a = load(p0), b = load(p0 + 4), c = load(p1), d = load(p1 + 4);
  const __m128 vx = _mm_set1_ps(fx), vy = _mm_set1_ps(fy);
  const __m128 top = _mm_add_ps(a, _mm_mul_ps(_mm_sub_ps(b, a), vx));
  const __m128 bottom = _mm_add_ps(c, _mm_mul_ps(_mm_sub_ps(d, c), vx));
  const __m128 v = _mm_add_ps(top, _mm_mul_ps(_mm_sub_ps(bottom, top), vy));
  const __m128i i = _mm_cvttps_epi32(_mm_add_ps(v, _mm_set1_ps(0.5f)));
  const __m128i packed = _mm_packus_epi16(_mm_packs_epi32(i, zero), zero);
  const int out = _mm_cvtsi128_si32(packed);
  std::memcpy(dst, &out, 4);
}
#else
inline constexpr bool kHaveSse2 = false;
inline void bilinear_u8x4(const std::uint8_t*, const std::uint8_t*, float, float, std::uint8_t*) {}
#endif

template <typename T, int kChannels>
class Sampler {
 public:
  using Acc = Accumulator<T>;

  Sampler(const PixelBuffer& image, Border border)
      : base_(reinterpret_cast<const T*>(image.data())),
        w_(image.width()),
        h_(image.height()),
        channels_(kChannels > 0 ? kChannels : image.channels()),
        stride_(static_cast<std::ptrdiff_t>(image.width()) * channels_),
        border_(border) {}

  int channels() const { return kChannels > 0 ? kChannels : channels_; }

  // acc += weight * (bilinear interpolation at (x, y)).
  void add_bilinear(double x, double y, Acc weight, Acc* acc) const {
    int x0, y0;
    const Acc fx = split(x, x0), fy = split(y, y0);
    const Acc w00 = (1 - fx) * (1 - fy) * weight, w10 = fx * (1 - fy) * weight;
    const Acc w01 = (1 - fx) * fy * weight, w11 = fx * fy * weight;
    const int n = channels();
    if (x0 >= 0 && y0 >= 0 && x0 + 1 < w_ && y0 + 1 < h_) {
      const T* p00 = base_ + y0 * stride_ + static_cast<std::ptrdiff_t>(x0) * n;
      const T* p01 = p00 + stride_;
      if constexpr (std::is_floating_point_v<T>) {
        // Zero-weight taps are skipped, not multiplied: 0 * inf would be NaN.
        add_tap(p00, w00, acc);
        add_tap(p00 + n, w10, acc);
        add_tap(p01, w01, acc);
        add_tap(p01 + n, w11, acc);
      } else {
        for (int c = 0; c < n; ++c)
          acc[c] += w00 * static_cast<Acc>(p00[c]) + w10 * static_cast<Acc>(p00[n + c]) +
                    w01 * static_cast<Acc>(p01[c]) + w11 * static_cast<Acc>(p01[n + c]);
      }
      return;
    }
    add_tap(tap(x0, y0), w00, acc);
    add_tap(tap(x0 + 1, y0), w10, acc);
    add_tap(tap(x0, y0 + 1), w01, acc);
    add_tap(tap(x0 + 1, y0 + 1), w11, acc);
  }

  // dst = bilinear interpolation at (x, y), rounded: the plain filter's own
  // path, with no accumulator in memory and, for 8-bit RGBA, four channels
  // at once in SSE2 (the 8-bit fast path).
  void bilinear(double x, double y, T* dst) const {
    int x0, y0;
    const Acc fx = split(x, x0), fy = split(y, y0);
    if constexpr (std::is_same_v<T, std::uint8_t> && kChannels == 4 && kHaveSse2) {
      if (x0 >= 0 && y0 >= 0 && x0 + 1 < w_ && y0 + 1 < h_) {
        const T* p00 = base_ + y0 * stride_ + static_cast<std::ptrdiff_t>(x0) * 4;
        bilinear_u8x4(p00, p00 + stride_, fx, fy, dst);
        return;
      }
    }
    Acc acc[kChannels > 0 ? kChannels : kMaxChannels] = {};
    add_bilinear(x, y, Acc(1), acc);
    for (int c = 0; c < channels(); ++c) dst[c] = store_sample<T>(acc[c]);
  }

  // acc += Catmull-Rom interpolation at (x, y), 4x4 taps.
  void add_bicubic(double x, double y, Acc* acc) const {
    int x0, y0;
    const Acc fx = split(x, x0), fy = split(y, y0);
    Acc wx[4], wy[4];
    cubic_weights(fx, wx);
    cubic_weights(fy, wy);
    const bool inside = x0 >= 1 && y0 >= 1 && x0 + 2 < w_ && y0 + 2 < h_;
    for (int j = 0; j < 4; ++j) {
      if (wy[j] == 0) continue;
      for (int i = 0; i < 4; ++i) {
        const Acc wgt = wx[i] * wy[j];
        if (wgt == 0) continue;
        const T* p = inside ? base_ + (y0 - 1 + j) * stride_ + static_cast<std::ptrdiff_t>(x0 - 1 + i) * channels()
                            : tap(x0 - 1 + i, y0 - 1 + j);
        add_tap(p, wgt, acc);
      }
    }
  }

  // The stored pixel (x, y), which must lie inside the image.
  const T* pixel(int x, int y) const { return base_ + y * stride_ + static_cast<std::ptrdiff_t>(x) * channels(); }

 private:
  // floor and fraction; far-off positions (only reachable past the foldover
  // bound) are pulled in first so the int conversion stays defined. (Without
  // SSE4.1 std::floor is a libm call; truncating and stepping down is not.)
  static Acc split(double v, int& whole) {
    v = std::clamp(v, -1e9, 1e9);
    whole = static_cast<int>(v);
    if (v < whole) --whole;
    return static_cast<Acc>(v - whole);
  }

  void add_tap(const T* p, Acc weight, Acc* acc) const {
    if (!p || weight == 0) return;
    for (int c = 0; c < channels(); ++c) acc[c] += weight * static_cast<Acc>(p[c]);
  }

  // The pixel a tap at (x, y) reads under the border rule; nullptr: transparent.
  const T* tap(int x, int y) const {
    if (x < 0 || y < 0 || x >= w_ || y >= h_) {
      switch (border_) {
        case Border::Clamp:
          x = std::clamp(x, 0, w_ - 1);
          y = std::clamp(y, 0, h_ - 1);
          break;
        case Border::Wrap:
          x = ((x % w_) + w_) % w_;
          y = ((y % h_) + h_) % h_;
          break;
        case Border::Transparent:
          return nullptr;
      }
    }
    return pixel(x, y);
  }

  const T* base_;
  int w_, h_, channels_;
  std::ptrdiff_t stride_;
  Border border_;
};

}  // namespace deflect::warp
