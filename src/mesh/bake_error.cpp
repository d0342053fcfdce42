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

DeformationError::DeformationError(const DeflectorField& field, const BakeSettings& settings)
    : field_(field), settings_(settings) {
  const std::vector<Deflector>& d = field_.deflectors();
  const auto n = static_cast<std::uint32_t>(d.size());
  // D_i = max over later fields j meeting field i of |G_j| + D_j, from the
  // last field down; and the groups of overlapping fields (union-find).
  carried_.assign(n, 0.0);
  group_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) group_[i] = i;
  const auto root = [&](std::uint32_t i) {
    while (group_[i] != i) i = group_[i] = group_[group_[i]];
    return i;
  };
  for (std::uint32_t i = n; i-- > 0;)
    for (const std::uint32_t j : field_.later_overlaps(i)) {
      carried_[i] = std::max(carried_[i], length(d[j].gravity) + carried_[j]);
      const std::uint32_t a = root(i), b = root(j);
      if (a != b) group_[std::max(a, b)] = std::min(a, b);
    }
  for (std::uint32_t i = 0; i < n; ++i) group_[i] = root(i);
  std::vector<BallBVH<3>::Ball> balls;
  for (std::uint32_t i = 0; i < n; ++i)
    if (carried_[i] > 0) {
      balls.push_back({d[i].center, d[i].radius + carried_[i]});
      reach_field_.push_back(i);
    }
  reach_ = BallBVH<3>(std::move(balls));
}

template <typename Distance>
double DeformationError::smallest_field_near(const Vec3& lo, const Vec3& hi, const Distance& distance_to) const {
  const std::vector<Deflector>& fields = field_.deflectors();
  // The fields that meet the piece itself. Only they can move its points
  // first: a piece they all miss is never moved.
  thread_local std::vector<std::uint32_t> direct;
  direct.clear();
  double r = kInf;
  field_.bvh().for_each_overlapping_box(lo, hi, [&](std::uint32_t i) {
    const Deflector& d = fields[i];
    if (distance_to(d.center) < d.radius) r = std::min(r, d.radius), direct.push_back(i);
  });
  if (direct.empty() || reach_field_.empty()) return r;
  // Then the fields later ones can carry its points into. Each counts with its
  // own radius, as a field meeting the piece does: the samples are spaced by
  // the field's size where it acts.
  reach_.for_each_overlapping_box(lo, hi, [&](std::uint32_t k) {
    const std::uint32_t i = reach_field_[k];
    const Deflector& d = fields[i];
    if (d.radius >= r) return;  // a larger field changes nothing
    const double reach = d.radius + carried_[i];
    if (!(distance_to(d.center) < reach)) return;
    for (const std::uint32_t j : direct)
      if (j > i && group_[j] == group_[i] && length(fields[j].center - d.center) < fields[j].radius + reach) {
        r = d.radius;
        return;
      }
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
