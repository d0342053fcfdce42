#pragma once
#include "core/vec.h"

namespace deflect {

// Lights live in the viewed (deformed) world: that is where shadow rays start.
struct Light {
  enum class Type { Point, Directional };
  Type type = Type::Point;
  Vec3 position{};            // point lights
  Vec3 direction{{0, -1, 0}};  // directional lights: the direction light travels
  Vec3 intensity{{1, 1, 1}};   // point lights fall off with the squared distance
};

}  // namespace deflect
