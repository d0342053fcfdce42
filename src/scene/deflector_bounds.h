#pragma once
// Bounds on a deflector's numbers, for the scene loader and the 2-D warp alike.
// A centre at 1e200 or a radius of 1e-300 once overflowed the field's lookup
// grid (found by fuzzing; the grid now counts its cells in floating point). The
// bounds stay as a second line: far beyond any useful scene (world units) or
// image (pixels), they keep spread / radius inside a 64-bit integer, and a
// number that large in a scene is far more likely a typo than a wish.
#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>

#include "core/deflector.h"

namespace deflect {

// "|G|/R = 0.6495 breaks the bound ... = 0.6495 R" said nothing: |G|/R
// and the bound, each with the fewest digits (4 at least) that tell them apart.
struct StrengthText {
  std::string strength, bound;
};
inline StrengthText strength_text(double strength) {
  for (int digits = 4;; ++digits) {
    StrengthText t{fmt::format("{:.{}f}", strength, digits), fmt::format("{:.{}f}", kFoldoverBound, digits)};
    if (t.strength != t.bound || digits >= 17) return t;
  }
}

inline constexpr double kMaxDeflectorCoordinate = 1e9;  // centre and gravity components
inline constexpr double kMinDeflectorRadius = 1e-9;
inline constexpr double kMaxDeflectorRadius = 1e9;

struct DeflectorBoundsProblem {
  const char* key;  // "center", "gravity" or "radius"
  std::string what;
};

template <std::size_t N>
std::optional<DeflectorBoundsProblem> deflector_bounds_problem(const DeflectorN<N>& d) {
  for (std::size_t i = 0; i < N; ++i)
    if (!(std::abs(d.center[i]) <= kMaxDeflectorCoordinate))
      return DeflectorBoundsProblem{"center", fmt::format("center coordinate {} lies outside -{:g}..{:g}", d.center[i],
                                                          kMaxDeflectorCoordinate, kMaxDeflectorCoordinate)};
  for (std::size_t i = 0; i < N; ++i)
    if (!(std::abs(d.gravity[i]) <= kMaxDeflectorCoordinate))
      return DeflectorBoundsProblem{"gravity", fmt::format("gravity component {} lies outside -{:g}..{:g}",
                                                           d.gravity[i], kMaxDeflectorCoordinate,
                                                           kMaxDeflectorCoordinate)};
  if (!(d.radius >= kMinDeflectorRadius && d.radius <= kMaxDeflectorRadius))
    return DeflectorBoundsProblem{"radius", fmt::format("radius {} lies outside {:g}..{:g}", d.radius,
                                                        kMinDeflectorRadius, kMaxDeflectorRadius)};
  return std::nullopt;
}

}  // namespace deflect
