#pragma once
// Surface appearance: Lambert plus Blinn-Phong, with an optional solid checker
// evaluated at T(p), in the undeformed object's own space, so the texture
// follows the deformation.
#include <cmath>
#include <optional>

#include "core/vec.h"

namespace deflect {

struct SolidChecker {
  double scale = 0.25;            // edge length of one cube of the checker
  Vec3 other_color{{0.1, 0.1, 0.1}};

  bool odd(const Vec3& p) const {
    const long s = static_cast<long>(std::floor(p[0] / scale)) + static_cast<long>(std::floor(p[1] / scale)) +
                   static_cast<long>(std::floor(p[2] / scale));
    return (s & 1) != 0;
  }
};

struct Material {
  Vec3 color{{0.8, 0.8, 0.8}};
  double ambient = 0.1;
  double diffuse = 0.9;
  double specular = 0.0;   // weight of the Blinn-Phong highlight
  double shininess = 32.0;
  std::optional<SolidChecker> checker;

  // `surface`: the colour the shape itself gives the point (a mesh file's
  // material), which stands in for `color`.
  Vec3 albedo(const Vec3& object_point, const std::optional<Vec3>& surface = std::nullopt) const {
    return checker && checker->odd(object_point) ? checker->other_color : surface.value_or(color);
  }
};

}  // namespace deflect
