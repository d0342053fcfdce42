#include "volume/volume_lighting.h"

#include <cmath>

namespace deflect {

VolumeLighting::VolumeLighting(const std::vector<Light>& lights, const VolumeShading& shading,
                               const SpecularTable& specular, const Vec3& view_direction)
    : lights_(lights), shading_(shading), specular_(specular), view_(view_direction) {
  for (const Light& light : lights_)
    if (light.type == Light::Type::Directional && directional_count_ < kInline) {
      const Vec3 l = normalize(-light.direction);
      directional_[directional_count_++] = {l, normalize(l - view_), light.intensity};
    }
}

Vec3 VolumeLighting::shade(const Vec3& albedo, Vec3 normal, const Vec3& x, bool two_sided) const {
  const double len2 = length_squared(normal);
  if (!(len2 > 0)) return albedo * (shading_.ambient + shading_.diffuse);
  normal = normal / std::sqrt(len2);
  if (!two_sided && dot(normal, view_) > 0) normal = -normal;
  Vec3 diffuse{}, highlight{};
  for (std::size_t k = 0; k < directional_count_; ++k) {
    const Directional& d = directional_[k];
    double cosine = dot(normal, d.to_light);
    if (two_sided) cosine = std::abs(cosine);
    if (cosine <= 0) continue;
    diffuse += d.intensity * cosine;
    if (shading_.specular > 0) highlight += d.intensity * (shading_.specular * specular_(std::abs(dot(normal, d.half))));
  }
  std::size_t directional_seen = 0;
  for (const Light& light : lights_) {
    if (light.type == Light::Type::Directional && directional_seen++ < kInline) continue;  // done above
    Vec3 l = -light.direction, e = light.intensity;
    if (light.type == Light::Type::Point) {
      l = light.position - x;
      const double d2 = length_squared(l);
      if (!(d2 > 0)) continue;
      e = e / d2;
    }
    l = normalize(l);
    double cosine = dot(normal, l);
    if (two_sided) cosine = std::abs(cosine);
    if (cosine <= 0) continue;
    diffuse += e * cosine;
    if (shading_.specular > 0) highlight += e * (shading_.specular * specular_(std::abs(dot(normal, normalize(l - view_)))));
  }
  return hadamard(albedo, splat<3>(shading_.ambient) + diffuse * shading_.diffuse) + highlight;
}

}  // namespace deflect
