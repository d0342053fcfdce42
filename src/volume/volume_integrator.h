#pragma once
// Integrates a scene's volumes along one sight ray, up to where a surface hit
// ends it, in the volume's own space (so through deflector fields the samples
// follow the curve q(t) = T_all(L(t))):
//   dvr: emission-absorption front to back; a sample standing for ray-space
//        length dt gets alpha' = 1 - (1 - alpha_step)^(dt / h) (paper, 4.3);
//   mip: the largest value, shown through the transfer function;
//   iso: the first crossing of the iso-value, refined on the true curve and
//        shaded with the apparent normal J^T grad V.
// Colours are premultiplied by alpha; the caller composites them over what
// lies behind (a surface or the background).
#include <limits>
#include <vector>

#include "render/scene.h"
#include "volume/ray_legs.h"

namespace deflect {

struct VolumeLayer {
  Vec3 color;      // premultiplied
  double alpha = 0;
  double t_first = std::numeric_limits<double>::infinity();  // where it starts to show
  bool truncated = false;  // the ray's flattening ran out of pieces (max_pieces_per_ray)
};

struct VolumeScratch {
  RayLegScratch leg_scratch;
  std::vector<RayLeg> legs;
  std::vector<VolumeLayer> layers;
};

// One volume along prepared legs of `ray`, whose curved legs stray at most
// `chord_error` from the curve.
VolumeLayer integrate_volume(const Scene& scene, const SceneVolume& volume, const std::vector<RayLeg>& legs,
                             const Ray& ray, const Tolerance& chord_error);

// Every volume of the scene over [0, t_end), composited front to back in the
// order the ray meets them (exact for volumes that do not overlap along it).
// `straight`: the ray crosses no deflector's ball (see build_ray_legs).
VolumeLayer integrate_volumes(const Scene& scene, const Ray& ray, double t_end, const Tolerance& tolerance,
                              VolumeScratch& scratch, bool straight = false);

}  // namespace deflect
