#pragma once
// The pinhole and orthographic cameras, with the exact conventions of the scene
// format: pixel (i, j), i from the left and j from the top, sample offset (sx, sy).
#include <cmath>

#include "core/ray.h"
#include "core/tolerance.h"

namespace deflect {

struct Camera {
  enum class Type { Perspective, Orthographic };
  Type type = Type::Perspective;
  Vec3 position{{0, 0, 5}};
  Vec3 look_at{{0, 0, 0}};
  Vec3 up{{0, 1, 0}};
  double fov = 40.0;     // vertical field of view in degrees (perspective)
  double height = 2.0;   // world units across the film's height (orthographic)

  // Half the film's height at unit distance (perspective) or in world units (orthographic).
  double half_extent() const {
    return type == Type::Perspective ? std::tan(fov * 0.5 * 3.14159265358979323846 / 180.0)
                                     : height * 0.5;
  }

  // Ray through film position (px, py) = (i + sx, j + sy) on a width x height film.
  Ray generate(double px, double py, int width, int height_px) const;

  // The default flattening tolerance: an eighth of a pixel's footprint at the
  // distance where the curve is (perspective), or everywhere (orthographic).
  // A silhouette may move by up to the tolerance, and a deflected render is
  // compared with its baked mesh, which may be off by as much again: at a
  // quarter, thin models (legs, fins) lost more than 1% of their coverage
  // between the two at 256 x 256.
  Tolerance default_tolerance(int height_px) const {
    const double pixel = 2.0 * half_extent() / height_px;
    if (type == Type::Orthographic) return {0.125 * pixel, 0.0};
    return {1e-9, 0.125 * pixel};
  }
};

// A camera's rays for one film: the frame (two normalisations and a tangent)
// is worked out once instead of for every ray, which a frame of mostly cheap
// rays (a volume's, most of which miss what can show) felt. The same
// arithmetic as Camera::generate, which uses it: the rays are bit for bit the same.
class CameraRays {
 public:
  CameraRays(const Camera& camera, int width, int height_px)
      : camera_(camera),
        f_(normalize(camera.look_at - camera.position)),
        r_(normalize(cross(f_, camera.up))),
        u_(cross(r_, f_)),
        e_(camera.half_extent()),
        width_(width),
        height_(height_px) {}

  Ray at(double px, double py) const {
    const double x = (2.0 * px / width_ - 1.0) * e_ * width_ / height_;
    const double y = (1.0 - 2.0 * py / height_) * e_;
    if (camera_.type == Camera::Type::Orthographic) return {camera_.position + r_ * x + u_ * y, f_};
    return {camera_.position, normalize(f_ + r_ * x + u_ * y)};
  }

 private:
  const Camera& camera_;
  Vec3 f_, r_, u_;
  double e_;
  int width_, height_;
};

inline Ray Camera::generate(double px, double py, int width, int height_px) const {
  return CameraRays(*this, width, height_px).at(px, py);
}

}  // namespace deflect
