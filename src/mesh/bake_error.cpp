#include "mesh/bake_error.h"

#include <algorithm>
#include <limits>

#include "mesh/closest_point.h"

namespace deflect {
namespace {

// A piece a field reaches is split until it is shorter than this fraction of
// the field's radius: the error samples along it are then dense enough that no
// field slips between them, however small it is.
constexpr double kResolution = 0.5;
constexpr double kInf = std::numeric_limits<double>::infinity();
// The samples are held to this fraction of the tolerance: the deviation can
// peak between them. For a deviation quadratic over the piece (T^-1 smooth at
// the piece's size) the peak is at most 1.067 times the largest sample (a
// numerical search over random quadratic maps); higher-order terms near the
// teapot's spout tip took it to 1.13. 0.85 leaves room for 1.18.
constexpr double kSampleMargin = 0.85;

double segment_distance(const Vec3& c, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = length_squared(ab);
  const double s = l2 > 0 ? std::clamp(dot(c - a, ab) / l2, 0.0, 1.0) : 0.0;
  return length(a + ab * s - c);
}

}  // namespace

template <typename Distance>
double DeformationError::smallest_field_near(const Vec3& lo, const Vec3& hi, const Distance& distance_to) const {
  double r = kInf;
  field_.bvh().for_each_overlapping_box(lo, hi, [&](std::uint32_t i) {
    const Deflector& d = field_.deflectors()[i];
    if (distance_to(d.center) < d.radius) r = std::min(r, d.radius);
  });
  return r;
}

bool DeformationError::reaches(const Vec3& lo, const Vec3& hi) const {
  bool any = false;
  field_.bvh().for_each_overlapping_box(lo, hi, [&](std::uint32_t) { any = true; });
  return any;
}

// The renderer's tolerance at this point's distance from the camera.
double DeformationError::allowed(const Vec3& baked_point) const {
  return settings_.tolerance.at(length(baked_point - settings_.eye));
}

// How far T^-1 of a point of the flat piece lies from the point the baked piece
// puts there instead (the same barycentric mix of its baked corners).
double DeformationError::error(const Vec3& original, const Vec3& interpolated_baked) const {
  return length(field_.inverse(original) - interpolated_baked);
}

bool DeformationError::edge_needs_split(const Vec3& pa, const Vec3& pb, const Vec3& ba, const Vec3& bb) const {
  const double r = smallest_field_near(min(pa, pb), max(pa, pb), [&](const Vec3& c) { return segment_distance(c, pa, pb); });
  if (r == kInf) return false;
  const double len = length(pb - pa);
  if (len > kResolution * r) return true;
  const double tol = kSampleMargin * allowed((ba + bb) * 0.5);
  if (len <= 1e-3 * tol) return false;  // nothing left to gain: stop refining rounding noise
  // At this size T^-1 is smooth along the edge: its deviation is close to a
  // parabola, largest mid-edge; the quarter points guard the rest.
  for (const double s : {0.5, 0.25, 0.75})
    if (error(pa + (pb - pa) * s, ba + (bb - ba) * s) > tol) return true;
  return false;
}

bool DeformationError::triangle_needs_split(const Vec3& pa, const Vec3& pb, const Vec3& pc, const Vec3& ba,
                                            const Vec3& bb, const Vec3& bc) const {
  const double r = smallest_field_near(min(pa, min(pb, pc)), max(pa, max(pb, pc)), [&](const Vec3& p) {
    return length(closest_point_on_triangle(p, pa, pb, pc).point - p);
  });
  if (r == kInf) return false;
  const double longest = std::max({length(pb - pa), length(pc - pb), length(pa - pc)});
  if (longest > kResolution * r) return true;
  const double tol = kSampleMargin * allowed((ba + bb + bc) / 3.0);
  // The centroid, then the centroids of the three corner quarters.
  const Vec3 centre = field_.inverse((pa + pb + pc) / 3.0);
  if (length(centre - (ba + bb + bc) / 3.0) > tol) return true;
  static constexpr double kQuarters[3][3] = {{2.0 / 3, 1.0 / 6, 1.0 / 6}, {1.0 / 6, 2.0 / 3, 1.0 / 6}, {1.0 / 6, 1.0 / 6, 2.0 / 3}};
  for (const auto& w : kQuarters)
    if (error(pa * w[0] + pb * w[1] + pc * w[2], ba * w[0] + bb * w[1] + bc * w[2]) > tol) return true;
  // Within the tolerance everywhere, a baked triangle can still lie face down:
  // where T^-1 stretches very unevenly (the teapot's spout tip) it squeezes
  // triangles into slivers thinner than the tolerance. It must face as the
  // deformed surface does at its centre, J^T n (n the flat piece's normal).
  if (longest > 1e-3 * tol) {
    const Vec3 facing = field_.jacobian(centre).transposed() * cross(pb - pa, pc - pa);
    if (!(dot(cross(bb - ba, bc - ba), facing) > 0)) return true;
  }
  return false;
}

}  // namespace deflect
