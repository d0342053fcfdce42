#pragma once
// Blinn-Phong for volume samples. Lights live in the viewed (deformed) world,
// like the apparent normals J^T grad V they meet; the highlight's power comes
// from a table. Up to kInline directional lights are set up once per sight ray
// (their half vectors), kept inline so making one allocates nothing.
#include <array>
#include <cmath>
#include <vector>

#include "core/ray.h"
#include "render/light.h"
#include "volume/float4.h"
#include "volume/scene_volume.h"

namespace deflect {

class VolumeLighting {
 public:
  VolumeLighting(const std::vector<Light>& lights, const VolumeShading& shading, const SpecularTable& specular,
                 const Vec3& view_direction);

  // Lights the colour (r, g, b) in place at sight-ray parameter t, for a
  // normal that need not be normalised: two-sided for dvr, where a gradient
  // has no outside; turned to face the viewer for iso-surfaces. Without a
  // gradient the colour is lit head-on. Float arithmetic: in a shaded dvr
  // frame this runs for most samples.
  void shade(float& r, float& g, float& b, const Vec3& normal, const Ray& ray, double t, bool two_sided) const {
    shade(r, g, b, static_cast<float>(normal[0]), static_cast<float>(normal[1]), static_cast<float>(normal[2]), ray, t,
          two_sided);
  }
  // The same for a float normal (straight dvr samples: the interpolated
  // gradient as fetched, with no round trip through doubles).
  void shade(float& r, float& g, float& b, float nx, float ny, float nz, const Ray& ray, double t,
             bool two_sided) const {
    const float len2 = nx * nx + ny * ny + nz * nz;
    if (!(len2 > 0)) {
      const float k = ambient_ + diffuse_;
      r *= k, g *= k, b *= k;
      return;
    }
    const float inv = 1.0f / std::sqrt(len2);
    if (!two_sided && nx * vx_ + ny * vy_ + nz * vz_ > 0) nx = -nx, ny = -ny, nz = -nz;
    float dr = 0, dg = 0, db = 0, sr = 0, sg = 0, sb = 0;
    for (std::size_t k = 0; k < directional_count_; ++k) {
      const Directional& d = directional_[k];
      const float dot_l = (nx * d.lx + ny * d.ly + nz * d.lz) * inv;
      const float cosine = two_sided ? std::abs(dot_l) : dot_l;
      if (!(cosine > 0)) continue;
      dr += d.er * cosine, dg += d.eg * cosine, db += d.eb * cosine;
      if (specular_weight_ > 0) {
        const float spec = specular_weight_ * specular_(std::abs(nx * d.hx + ny * d.hy + nz * d.hz) * inv);
        sr += d.er * spec, sg += d.eg * spec, sb += d.eb * spec;
      }
    }
    if (has_other_lights_) {
      Vec3 diffuse{}, highlight{};
      light_others({{nx, ny, nz}}, ray.at(t), two_sided, diffuse, highlight);
      dr += static_cast<float>(diffuse[0]), dg += static_cast<float>(diffuse[1]), db += static_cast<float>(diffuse[2]);
      sr += static_cast<float>(highlight[0]), sg += static_cast<float>(highlight[1]), sb += static_cast<float>(highlight[2]);
    }
    r = r * (ambient_ + diffuse_ * dr) + sr;
    g = g * (ambient_ + diffuse_ * dg) + sg;
    b = b * (ambient_ + diffuse_ * db) + sb;
  }

  // Whether shade_two_sided4 applies: only inline directional lights.
  bool four_wide() const { return !has_other_lights_; }
  // Two-sided shade() of four samples at once, lane for lane bit-identical
  // to it (the same operations in the same order, disabled lanes adding
  // zero), for four_wide() lightings: dvr frames shade most of their samples.
  void shade_two_sided4(Float4& r, Float4& g, Float4& b, Float4 nx, Float4 ny, Float4 nz) const {
    const Float4 len2 = nx * nx + ny * ny + nz * nz;
    const Float4 inv = 1.0f / sqrt4(len2);
    Float4 dr{}, dg{}, db{}, sr{}, sg{}, sb{};
    for (std::size_t k = 0; k < directional_count_; ++k) {
      const Directional& d = directional_[k];
      const Float4 dot_l = (nx * d.lx + ny * d.ly + nz * d.lz) * inv;
      const Float4 cosine = select4(dot_l < 0.0f, -dot_l, dot_l);
      const Int4 lit = cosine > 0.0f;
      dr += select4(lit, d.er * cosine, Float4{}), dg += select4(lit, d.eg * cosine, Float4{}),
          db += select4(lit, d.eb * cosine, Float4{});
      if (specular_weight_ > 0) {
        const Float4 h = nx * d.hx + ny * d.hy + nz * d.hz;
        const Float4 spec = specular_weight_ * specular_(select4(h < 0.0f, -h, h) * inv);
        sr += select4(lit, d.er * spec, Float4{}), sg += select4(lit, d.eg * spec, Float4{}),
            sb += select4(lit, d.eb * spec, Float4{});
      }
    }
    const Int4 has_normal = len2 > 0.0f;
    const Float4 head_on = Float4{} + (ambient_ + diffuse_);
    r = select4(has_normal, r * (ambient_ + diffuse_ * dr) + sr, r * head_on);
    g = select4(has_normal, g * (ambient_ + diffuse_ * dg) + sg, g * head_on);
    b = select4(has_normal, b * (ambient_ + diffuse_ * db) + sb, b * head_on);
  }

 private:
  struct Directional {
    float lx, ly, lz;  // towards the light
    float hx, hy, hz;  // the Blinn half vector
    float er, eg, eb;  // irradiance
  };
  static constexpr std::size_t kInline = 4;
  // The lights not kept inline (point lights, extra directional ones): the
  // diffuse irradiance and the highlight they add.
  void light_others(const Vec3& normal, const Vec3& x, bool two_sided, Vec3& diffuse, Vec3& highlight) const;

  const std::vector<Light>& lights_;
  const VolumeShading& shading_;
  const SpecularTable& specular_;
  Vec3 view_;
  std::array<Directional, kInline> directional_{};
  std::size_t directional_count_ = 0;
  bool has_other_lights_ = false;
  float ambient_ = 0, diffuse_ = 0, specular_weight_ = 0;
  float vx_ = 0, vy_ = 0, vz_ = 0;
};

}  // namespace deflect
