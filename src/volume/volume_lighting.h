#pragma once
// Blinn-Phong for volume samples. Lights live in the viewed (deformed) world,
// like the apparent normals J^T grad V they meet; the highlight's power comes
// from a table. Holds references only: cheap to make for every sight ray.
#include <array>
#include <vector>

#include "render/light.h"
#include "volume/scene_volume.h"

namespace deflect {

class VolumeLighting {
 public:
  VolumeLighting(const std::vector<Light>& lights, const VolumeShading& shading, const SpecularTable& specular,
                 const Vec3& view_direction);

  // The lit colour of `albedo` at view point x with a (not normalised) normal:
  // two-sided for dvr, where a gradient has no outside; facing the viewer for
  // iso-surfaces. Without a gradient: lit head-on.
  Vec3 shade(const Vec3& albedo, Vec3 normal, const Vec3& x, bool two_sided) const;

 private:
  // Directional lights with their half vectors worked out once per ray; kept
  // inline (no allocation per ray). Point lights and any beyond kInline are
  // handled per sample.
  struct Directional {
    Vec3 to_light, half, intensity;
  };
  static constexpr std::size_t kInline = 4;
  std::array<Directional, kInline> directional_{};
  std::size_t directional_count_ = 0;
  const std::vector<Light>& lights_;
  const VolumeShading& shading_;
  const SpecularTable& specular_;
  Vec3 view_;
};

}  // namespace deflect
