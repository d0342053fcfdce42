#include "volume/volume_lighting.h"

namespace deflect {

VolumeLighting::VolumeLighting(const std::vector<Light>& lights, const VolumeShading& shading,
                               const SpecularTable& specular, const Vec3& view_direction)
    : lights_(lights), shading_(shading), specular_(specular), view_(view_direction) {
  const auto f = [](double x) { return static_cast<float>(x); };
  ambient_ = f(shading.ambient);
  diffuse_ = f(shading.diffuse);
  specular_weight_ = f(shading.specular);
  vx_ = f(view_[0]), vy_ = f(view_[1]), vz_ = f(view_[2]);
  for (const Light& light : lights_) {
    if (light.type != Light::Type::Directional || directional_count_ == kInline) {
      has_other_lights_ = true;
      continue;
    }
    const Vec3 l = normalize(-light.direction), h = normalize(l - view_), e = light.intensity;
    directional_[directional_count_++] = {f(l[0]), f(l[1]), f(l[2]), f(h[0]), f(h[1]),
                                          f(h[2]), f(e[0]), f(e[1]), f(e[2])};
  }
}

void VolumeLighting::light_others(const Vec3& normal, const Vec3& x, bool two_sided, Vec3& diffuse,
                                  Vec3& highlight) const {
  const Vec3 n = normalize(normal);
  std::size_t directional_seen = 0;
  for (const Light& light : lights_) {
    if (light.type == Light::Type::Directional && directional_seen++ < kInline) continue;  // the inline ones
    Vec3 l = -light.direction, e = light.intensity;
    if (light.type == Light::Type::Point) {
      l = light.position - x;
      const double d2 = length_squared(l);
      if (!(d2 > 0)) continue;
      e = e / d2;
    }
    l = normalize(l);
    const double cosine = two_sided ? std::abs(dot(n, l)) : dot(n, l);
    if (!(cosine > 0)) continue;
    diffuse += e * cosine;
    if (shading_.specular > 0)
      highlight += e * (shading_.specular * specular_(static_cast<float>(std::abs(dot(n, normalize(l - view_))))));
  }
}

}  // namespace deflect
