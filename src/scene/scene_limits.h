#pragma once
// Sizes that come from outside are bounded before anything is allocated.
#include <fmt/format.h>

#include <cstddef>
#include <string>
#include <vector>

#include "render/scene.h"
#include "scene/memory_limit.h"
#include "scene/json/input_error.h"
#include "scene/json/json_reader.h"

namespace deflect {

// The film's own limits (kMaxFilmSide, kMaxFilmPixels, kMaxSpp) are in render/scene.h.
// What one pixel of film costs while rendering and writing: float RGBA plus the 8-bit copy.
inline constexpr double kFilmBytesPerPixel = 4 * sizeof(float) + 4;
inline constexpr std::size_t kMaxDeflectors = 1'000'000;
inline constexpr int kMaxCsgDepth = 64;

inline void check_film_limits(const Film& f, const ObjectReader& r, std::uint64_t max_memory) {
  if (f.width < 1 || f.width > kMaxFilmSide)
    fail_at(r.loc("width"), fmt::format("/film/width: {} is outside 1..{}", f.width, kMaxFilmSide));
  if (f.height < 1 || f.height > kMaxFilmSide)
    fail_at(r.loc("height"), fmt::format("/film/height: {} is outside 1..{}", f.height, kMaxFilmSide));
  const double pixels = static_cast<double>(f.width) * f.height;
  if (pixels > kMaxFilmPixels)
    fail_at(r.loc("width"), fmt::format("/film: {}x{} is {:.0f} pixels, more than 268435456 (2^28)", f.width, f.height,
                                        pixels));
  const double bytes = pixels * kFilmBytesPerPixel;
  if (const std::string excess = memory_excess(bytes, max_memory, fmt::format("a {}x{} film", f.width, f.height));
      !excess.empty())
    fail_at(r.loc("width"), "/film: " + excess);
  if (f.spp < 1 || f.spp > kMaxSpp)
    fail_at(r.loc("spp"), fmt::format("/film/spp: {} is outside 1..{}", f.spp, kMaxSpp));
}

// A required array of numbers, each element checked.
inline std::vector<double> read_number_list(ObjectReader& r, const std::string& key) {
  (void)r.required(key);
  std::vector<double> out;
  const std::string at = r.pointer(key);
  for (std::size_t k = 0, n = read_array_size(r.document(), at); k < n; ++k)
    out.push_back(read_number(r.document(), at + "/" + std::to_string(k)));
  return out;
}
inline void check_deflector_count(std::size_t n, const ObjectReader& r) {
  if (n > kMaxDeflectors)
    fail_at(r.loc(""), fmt::format("/deflectors: more than {} deflectors", kMaxDeflectors));
}

}  // namespace deflect
