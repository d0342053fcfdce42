#include "core/curved_ray.h"

#include <algorithm>
#include <cmath>

namespace deflect {
namespace {

constexpr double kInvSqrt3 = 0.57735026918962576;
constexpr int kMaxDepth = 24;
constexpr std::size_t kDirectPieces = 4;
constexpr int kSplit = 4;

// Maximum of u (1 - u^2) over [ua, ub] within [0, 1]: |grad S| = 4 u (1 - u^2) / R.
double max_slope_factor(double ua, double ub) {
  const auto f = [](double u) { return u * (1.0 - u * u); };
  if (ua <= kInvSqrt3 && kInvSqrt3 <= ub) return f(kInvSqrt3);
  return std::max(f(ua), f(ub));
}

// Maximum over [ua, ub] of the Hessian of S in units of 4 / R^2: its eigenvalues
// are -(1 - u^2) (across) and -(1 - 3 u^2) (radial). Both magnitudes are monotone
// or V-shaped on [0, 1], so the maximum sits at an end of the range.
double max_curvature_factor(double ua, double ub) {
  const auto h = [](double u) { return std::max(std::abs(1.0 - u * u), std::abs(1.0 - 3.0 * u * u)); };
  return std::max(h(ua), h(ub));
}

}  // namespace

CurvedRay::CurvedRay(const DeflectorField& field, const Ray& ray, Interval range,
                     CurvedRayScratch& scratch)
    : field_(field), ray_(ray), scratch_(scratch) {
  auto& crossings = scratch_.crossings;
  crossings.clear();
  field_.bvh().for_each_along(ray_, range, [&](std::uint32_t i) {
    // A deflector without gravity is the identity: its ball bends nothing, so
    // the ray stays straight (and bit-identical to a scene without it).
    const Deflector& d = field_.deflectors()[i];
    if (d.gravity == Vec3{}) return;
    if (auto overlap = d.ray_overlap(ray_)) {
      const Interval inside = overlap->intersect(range);
      if (!inside.empty() && inside.length() > 0) crossings.push_back({i, inside});
    }
  });
  std::sort(crossings.begin(), crossings.end(),
            [](const auto& a, const auto& b) { return a.range.lo < b.range.lo; });

  // Merge overlapping fields into curved parts; the gaps between are straight.
  double cursor = range.lo;
  for (std::size_t k = 0; k < crossings.size();) {
    Interval curved = crossings[k].range;
    for (++k; k < crossings.size() && crossings[k].range.lo <= curved.hi; ++k)
      curved.hi = std::max(curved.hi, crossings[k].range.hi);
    if (curved.lo > cursor) parts_.push_back({{cursor, curved.lo}, false});
    parts_.push_back({curved, true});
    cursor = curved.hi;
  }
  if (cursor < range.hi || parts_.empty()) parts_.push_back({{cursor, range.hi}, false});
}

// Every deflector that can act on a point of the part: the fields the ray
// crosses there, and transitively the later fields that overlap them.
void CurvedRay::collect_candidates(const RayPart& part) const {
  auto& cand = scratch_.candidates;
  cand.clear();
  if (scratch_.stamp.size() < field_.size()) scratch_.stamp.assign(field_.size(), 0);
  if (++scratch_.epoch == 0) {
    std::fill(scratch_.stamp.begin(), scratch_.stamp.end(), 0);
    scratch_.epoch = 1;
  }
  const std::uint32_t epoch = scratch_.epoch;
  for (const auto& c : scratch_.crossings)
    if (c.range.hi > part.range.lo && c.range.lo < part.range.hi && scratch_.stamp[c.deflector] != epoch) {
      scratch_.stamp[c.deflector] = epoch;
      cand.push_back(c.deflector);
    }
  for (std::size_t k = 0; k < cand.size(); ++k)
    for (std::uint32_t j : field_.later_overlaps(cand[k]))
      if (scratch_.stamp[j] != epoch) {
        scratch_.stamp[j] = epoch;
        cand.push_back(j);
      }
  std::sort(cand.begin(), cand.end());
}

double CurvedRay::curvature_bound(double t0, double t1) const {
  // Ball holding the image of the segment after each deflector in turn; with
  // unit d the straight segment has |c'| = 1 and c'' = 0.
  Vec3 center = ray_.at(0.5 * (t0 + t1));
  double radius = 0.5 * (t1 - t0);
  double speed = 1.0, accel = 0.0;  // bounds on |c'| and |c''|
  for (std::uint32_t k : scratch_.candidates) {
    const Deflector& d = field_.deflectors()[k];
    const double dist = length(center - d.center);
    if (dist - radius >= d.radius) continue;  // this deflector cannot touch the segment
    const double ua = std::max(0.0, dist - radius) / d.radius;
    const double ub = std::min(d.radius, dist + radius) / d.radius;
    const double g = length(d.gravity);
    const double jac = 1.0 + g * 4.0 * max_slope_factor(ua, ub) / d.radius;
    const double hess = g * 4.0 * max_curvature_factor(ua, ub) / (d.radius * d.radius);
    accel = hess * speed * speed + jac * accel;
    speed *= jac;
    center = d.transform(center);
    radius *= jac;
  }
  return accel;
}

FlattenStats CurvedRay::flatten(const RayPart& part, const Tolerance& tolerance,
                                std::size_t max_pieces, std::vector<PolylineVertex>& out) const {
  FlattenStats stats;
  collect_candidates(part);
  out.push_back({part.range.lo, point(part.range.lo)});
  auto& stack = scratch_.stack;
  stack.clear();
  stack.push_back({part.range.lo, part.range.hi, 0});
  while (!stack.empty()) {
    const auto seg = stack.back();
    stack.pop_back();
    const double h = seg.t1 - seg.t0;
    const double eps = tolerance.at(seg.t0);
    // Linear interpolation error of a C1, piecewise C2 curve: h^2/8 max|q''|,
    // so chords no longer than sqrt(8 eps / M) meet the tolerance.
    const double bound = curvature_bound(seg.t0, seg.t1);
    const double needed = bound > 0 ? h * std::sqrt(bound / (8.0 * eps)) : 0.0;
    const std::size_t budget = max_pieces - std::min(max_pieces, stats.pieces + stack.size());
    // A few equal chords settle the segment under its own bound; beyond that the
    // bound is likely loose, and quartering the segment tightens it locally.
    if (needed <= kDirectPieces || seg.depth >= kMaxDepth || budget <= kDirectPieces) {
      std::size_t n = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(needed)));
      if (n > budget || n > kDirectPieces) {
        stats.truncated = true;
        n = std::max<std::size_t>(1, std::min(budget, kDirectPieces));
      }
      for (std::size_t k = 1; k <= n; ++k) {
        const double t = k == n ? seg.t1 : seg.t0 + h * static_cast<double>(k) / static_cast<double>(n);
        out.push_back({t, point(t)});
      }
      stats.pieces += n;
      continue;
    }
    for (int k = kSplit; k-- > 0;)
      stack.push_back({seg.t0 + h * k / kSplit, k + 1 == kSplit ? seg.t1 : seg.t0 + h * (k + 1) / kSplit,
                       seg.depth + 1});
  }
  return stats;
}

}  // namespace deflect
