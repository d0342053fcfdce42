#pragma once
// A scene ready to render: built (and checked) by the scene loader, free of JSON.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/deflector_field.h"
#include "geometry/shape.h"
#include "render/camera.h"
#include "render/light.h"
#include "render/material.h"
#include "volume/scene_volume.h"

namespace deflect {

struct SceneObject {
  ShapePtr shape;
  Material material;
  // Its place in the scene file's "objects" (/objects/K), where volumes count
  // too: the number messages, bake names and `voxelize --object` use.
  std::size_t index = 0;
};

// What the renderer takes; the scene loader refuses anything outside, naming the line.
inline constexpr int kMaxFilmSide = 65536;
// 2^28 pixels: 5 GiB of film, and the most the image writers are asked to take.
inline constexpr double kMaxFilmPixels = 268435456.0;
inline constexpr int kMaxSpp = 65536;

struct Film {
  int width = 512;
  int height = 512;
  int spp = 1;
};

struct Scene {
  Camera camera;
  Film film;
  std::vector<SceneObject> objects;
  std::vector<SceneVolume> volumes;  // rendered along the same (curved) sight rays
  std::vector<Light> lights;
  DeflectorField field;
  std::optional<double> tolerance;  // absolute; unset means camera.default_tolerance()
  Vec3 background{{0.05, 0.05, 0.08}};
  std::size_t max_pieces_per_ray = 1u << 16;

  Tolerance flattening_tolerance() const {
    return tolerance ? Tolerance{*tolerance, 0.0} : camera.default_tolerance(film.height);
  }
};

}  // namespace deflect
