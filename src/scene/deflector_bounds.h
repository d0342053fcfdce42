#pragma once
// Bounds on a deflector's numbers, for the scene loader and the 2-D warp alike.
// The field's lookup grid divides the spread of the centres by a typical
// radius and turns the quotient into an integer, so a centre at 1e200 or a
// radius of 1e-300 overflowed that conversion (found by fuzzing). The bounds
// are far beyond any useful scene (world units) or image (pixels), and keep
// the quotient well inside a 64-bit integer.
#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>

#include "core/deflector.h"

namespace deflect {

inline constexpr double kMaxDeflectorCoordinate = 1e6;  // centre and gravity components
inline constexpr double kMinDeflectorRadius = 1e-6;
inline constexpr double kMaxDeflectorRadius = 1e6;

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
