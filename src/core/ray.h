#pragma once
#include "core/vec.h"

namespace deflect {

// A straight ray L(t) = origin + t * direction.
template <std::size_t N>
struct RayN {
  Vec<N> origin;
  Vec<N> direction;
  constexpr Vec<N> at(double t) const { return origin + direction * t; }
};
using Ray = RayN<3>;

}  // namespace deflect
