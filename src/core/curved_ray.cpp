#include "core/curved_ray.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/stop_request.h"

namespace deflect {
namespace {

constexpr double kInvSqrt3 = 0.57735026918962576;
// Halvings of a trial chord before the flattener gives up on the bound (a
// chord 2^-60 of the part's length: only a non-finite bound gets there).
constexpr int kMaxTries = 60;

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
  const auto visit = [&](std::uint32_t i) {
    // A deflector without gravity is the identity: its ball bends nothing, so
    // the ray stays straight (and bit-identical to a scene without it).
    const Deflector& d = field_.deflectors()[i];
    if (d.gravity == Vec3{}) return;
    if (auto overlap = d.ray_overlap(ray_)) {
      const Interval inside = overlap->intersect(range);
      if (!inside.empty() && inside.length() > 0) crossings.push_back({i, inside});
    }
  };
  // A few balls are cheaper to test one by one than to reach through the BVH;
  // every ray of a deflected scene, shadow rays included, starts here.
  constexpr std::size_t kDirect = 8;
  if (field_.size() <= kDirect) {
    for (std::uint32_t i = 0; i < field_.size(); ++i) visit(i);
  } else {
    field_.bvh().for_each_along(ray_, range, visit);
  }
  // Most rays cross a handful of fields: insertion sort, without std::sort's set-up.
  const auto earlier = [](const auto& a, const auto& b) { return a.range.lo < b.range.lo; };
  if (crossings.size() > 16) {
    std::sort(crossings.begin(), crossings.end(), earlier);
  } else {
    for (std::size_t k = 1; k < crossings.size(); ++k)
      for (std::size_t j = k; j > 0 && earlier(crossings[j], crossings[j - 1]); --j)
        std::swap(crossings[j], crossings[j - 1]);
  }

  // Merge overlapping fields into curved parts; the gaps between are straight.
  auto& parts = scratch_.parts;
  parts.clear();
  double cursor = range.lo;
  for (std::size_t k = 0; k < crossings.size();) {
    Interval curved = crossings[k].range;
    for (++k; k < crossings.size() && crossings[k].range.lo <= curved.hi; ++k)
      curved.hi = std::max(curved.hi, crossings[k].range.hi);
    if (curved.lo > cursor) parts.push_back({{cursor, curved.lo}, false});
    parts.push_back({curved, true});
    cursor = curved.hi;
  }
  if (cursor < range.hi || parts.empty()) parts.push_back({{cursor, range.hi}, false});
}

// Every deflector that can act on a point of the part: the fields the ray
// crosses there, and transitively the later fields that overlap them; with,
// for each, where the straight ray passes it.
void CurvedRay::collect_candidates(const RayPart& part) const {
  auto& cand = scratch_.closure;
  cand.clear();
  // Tens of thousands of fields along one ray take a while here too; on a
  // stop request the part is taken as straight, and the sample abandoned.
  if (stop_requested()) {
    scratch_.candidates.clear();
    return;
  }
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
  auto& out = scratch_.candidates;
  out.clear();
  double moved = 0;  // how far the candidates so far can move a point
  for (std::uint32_t k : cand) {
    const Deflector& d = field_.deflectors()[k];
    const double tc = dot(d.center - ray_.origin, ray_.direction);
    const double b2 = length_squared(ray_.at(tc) - d.center);
    const double a2 = d.radius * d.radius - b2;
    const double r2 = d.radius * d.radius;
    const double gravity = length(d.gravity);
    // The same hair of slack as piece_bound gives the line's own interval.
    const double reach = d.radius * (1 + 1e-9) + moved;
    const double reach2 = reach * reach - b2;
    const double half = reach2 > 0 ? std::sqrt(reach2) : -1.0;
    out.push_back({k, tc, a2, a2 > 0 ? std::sqrt(a2) : 0.0, gravity, 1.0 / (r2 * r2), tc - half, tc + half});
    moved += gravity;
  }
}

double CurvedRay::curvature_bound(const RayPart& part, double t0, double t1) const {
  collect_candidates(part);
  return piece_bound(t0, t1);
}

// The chain rule over the composition c_0 = L, c_{k+1} = T_k(c_k), with a ball
// holding the image of the segment after each deflector (docs/curved-rays.md).
// Until a first deflector acts the curve is the straight line itself, so that
// first one is bounded exactly along the line instead of over a ball: there
// q = L + G S(t) with S(t) = ((a^2 - s^2) / R^2)^2, s = t - tc, whence
// S' = -4 s (a^2 - s^2) / R^4 and S'' = (12 s^2 - 4 a^2) / R^4.
double CurvedRay::piece_bound(double t0, double t1) const {
  auto& active = scratch_.active;
  active.clear();
  double speed = 1.0, accel = 0.0;  // bounds on |c'| and |c''|
  // The ball holding the image of the segment so far; its centre is computed
  // only once a second deflector needs it: most pieces meet just one.
  Vec3 center;
  double radius = 0.5 * (t1 - t0);
  bool straight = true, center_known = false;
  std::uint32_t first = 0;
  for (const auto& c : scratch_.candidates) {
    const Deflector& d = field_.deflectors()[c.deflector];
    if (straight) {
      if (c.a2 <= 0) continue;  // the line misses the ball
      const double a = c.a;
      // A hair of slack, so a vertex that rounding puts on the sphere still
      // sees this deflector (it moves such a point by about G * 1e-18).
      const double slack = 1e-9 * d.radius;
      if (t1 - c.tc < -a - slack || t0 - c.tc > a + slack) continue;
      active.push_back(c.deflector);
      const double s0 = std::max(t0 - c.tc, -a), s1 = std::min(t1 - c.tc, a);
      double max_s2 = 0.0, max_s1 = 0.0;  // max |S''| R^4 and max |S'| R^4 / 4 over [s0, s1]
      if (s0 <= s1) {
        const auto f2 = [&](double s) { return std::abs(12.0 * s * s - 4.0 * c.a2); };
        const auto f1 = [&](double m) { return m * (c.a2 - m * m); };
        const bool spans_zero = s0 <= 0 && 0 <= s1;
        max_s2 = std::max({f2(s0), f2(s1), spans_zero ? 4.0 * c.a2 : 0.0});
        const double m0 = spans_zero ? 0.0 : std::min(std::abs(s0), std::abs(s1));
        const double m1 = std::max(std::abs(s0), std::abs(s1));
        const double peak = a * kInvSqrt3;
        max_s1 = (m0 <= peak && peak <= m1) ? f1(peak) : std::max(f1(m0), f1(m1));
      }
      accel = c.gravity * max_s2 * c.inv_r4;
      speed = 1.0 + c.gravity * 4.0 * max_s1 * c.inv_r4;
      radius = 0.5 * (t1 - t0) * speed;
      first = c.deflector;
      straight = false;
      continue;
    }
    if (!center_known) {
      // The reach saves building the ball; once it is built, testing the ball
      // itself is as cheap, and with many candidates the extra test costs more
      // than it saves (about 8% of a frame through 10,000 fields).
      if (t1 < c.reach_lo || t0 > c.reach_hi) continue;  // the curve cannot be in this ball here
      center = field_.deflectors()[first].transform(ray_.at(0.5 * (t0 + t1)));
      center_known = true;
    }
    const double reach = d.radius + radius;
    const double dist2 = length_squared(center - d.center);
    if (dist2 >= reach * reach) continue;  // this deflector cannot touch the segment
    active.push_back(c.deflector);
    const double dist = std::sqrt(dist2);
    const double ua = std::max(0.0, dist - radius) / d.radius;
    const double ub = std::min(d.radius, dist + radius) / d.radius;
    const double jac = 1.0 + c.gravity * 4.0 * max_slope_factor(ua, ub) / d.radius;
    const double hess = c.gravity * 4.0 * max_curvature_factor(ua, ub) / (d.radius * d.radius);
    accel = hess * speed * speed + jac * accel;
    speed *= jac;
    center = d.transform(center);
    radius *= jac;
  }
  return accel;
}

FlattenStats CurvedRay::flatten(const RayPart& part, const Tolerance& tolerance,
                                std::size_t max_pieces, std::vector<PolylineVertex>& out) const {
  PartFlattener flattener(*this, part, tolerance, max_pieces);
  out.push_back(flattener.vertex());
  while (flattener.next()) out.push_back(flattener.vertex());
  return flattener.stats();
}

PartFlattener::PartFlattener(const CurvedRay& ray, const RayPart& part, const Tolerance& tolerance,
                             std::size_t max_pieces, const std::vector<TargetBox>* targets)
    : ray_(ray),
      part_(part),
      tolerance_(tolerance),
      max_pieces_(max_pieces),
      targets_(targets),
      step_(part.range.length()),
      near_(part.range) {
  ray_.collect_candidates(part_);
  vertex_ = {part_.range.lo, point(part_.range.lo)};
  if (targets_) {
    near_ = near_targets();
    step_ = near_.length();
  }
}

// Each candidate moves a point by G S with S in [0, 1], so over the part the
// curve lies within L(t) + D, D the box of all sums of [0, 1] G over the
// candidates. The curve can meet a target box B only where the line meets
// B - D; elsewhere the convex hull of line + D misses B, and so do its chords.
Interval PartFlattener::near_targets() const {
  Vec3 push_lo{}, push_hi{};
  for (const auto& c : ray_.scratch_.candidates) {
    const Vec3& g = ray_.field().deflectors()[c.deflector].gravity;
    push_lo = push_lo + min(g, Vec3{});
    push_hi = push_hi + max(g, Vec3{});
  }
  const Ray& line = ray_.ray();
  const Vec3 inv{{1.0 / line.direction[0], 1.0 / line.direction[1], 1.0 / line.direction[2]}};
  Interval near{part_.range.hi, part_.range.lo};  // empty, grown by each box the line meets
  for (const TargetBox& b : *targets_) {
    Interval in = part_.range;
    for (int i = 0; i < 3; ++i) {
      double lo = b.lo[i] - push_hi[i], hi = b.hi[i] - push_lo[i];
      // A hair of slack against the rounding of the slab test.
      const double hair = 1e-9 * (std::abs(lo) + std::abs(hi) + 1.0);
      lo -= hair, hi += hair;
      const double o = line.origin[i];
      if (line.direction[i] == 0) {
        if (o < lo || o > hi) in = {in.hi, in.lo};
        continue;
      }
      double a = (lo - o) * inv[i], z = (hi - o) * inv[i];
      if (a > z) std::swap(a, z);
      in = {std::max(in.lo, a), std::min(in.hi, z)};
    }
    if (in.lo <= in.hi) near = {std::min(near.lo, in.lo), std::max(near.hi, in.hi)};
  }
  // No box near: the part is one clear chord.
  if (near.lo > near.hi) return {part_.range.hi, part_.range.hi};
  return near;
}

// T_all in index order, each deflector acting if it holds the point as the
// earlier ones left it; over the part, only candidates can.
Vec3 PartFlattener::point(double t) const {
  if (!part_.range.contains(t)) return ray_.point(t);
  const auto& ds = ray_.field().deflectors();
  Vec3 p = ray_.ray().at(t);
  for (const auto& c : ray_.scratch_.candidates) {
    const Deflector& d = ds[c.deflector];
    if (d.contains(p)) p = d.transform(p);
  }
  return p;
}

// One chord [t, t1], accepted when the bound M over that very range gives
// (t1 - t)^2 M / 8 <= eps, the interpolation error of a C1, piecewise C2 curve.
// A failed trial takes the chord its own bound allows if
// that is at least half the trial; otherwise it halves and bounds again, since
// a bound over a long range picks up the worst curvature anywhere on it. The
// next chord starts from the length the last bound allowed, so most chords
// take one or two bound evaluations and come out near the longest the bound permits.
bool PartFlattener::next() {
  const double t = vertex_.t;
  if (!(t < part_.range.hi)) return false;
  // A stop request (Ctrl-C) spends the budget: the rest of the part is one
  // chord, so a ray through tens of thousands of fields ends at once; the
  // renderer then drops the pixel in flight and stops.
  const bool last = stats_.pieces + 1 >= max_pieces_ || stop_requested();
  if (!last && (t < near_.lo || t >= near_.hi)) {
    // A stretch before or after every target: one clear chord, whatever its curvature.
    const double t1 = t < near_.lo ? near_.lo : part_.range.hi;
    clear_ = true;
    vertex_ = {t1, point(t1)};
    ++stats_.pieces;
    return true;
  }
  const double hi = last ? part_.range.hi : near_.hi;
  const double rem = hi - t;
  const double eps = tolerance_.at(t);
  // Near the end, two equal chords rather than a long one and a sliver.
  double h = last || step_ >= rem ? rem : 2.0 * step_ >= rem ? 0.5 * rem : step_;
  double t1 = h >= rem ? hi : t + h;
  double fit = 0.0;
  clear_ = false;
  const double allowed = 8.0 * eps;  // h^2 M may reach this
  for (int tries = 0;; ++tries) {
    const double m = ray_.piece_bound(t, t1);
    ++stats_.bounds;
    // The test itself needs no square root: most trials pass, and their
    // length for the next trial, min(fit, 4 h), is then off the branch's path.
    if (!(m > 0) || h * h * m <= allowed) {
      fit = !(m > 0) || 16.0 * h * h * m <= allowed ? 4.0 * h : std::sqrt(allowed / m);
      break;
    }
    fit = std::sqrt(allowed / m);
    if (last || tries == kMaxTries) {
      stats_.truncated = true;
      break;
    }
    if (fit > 0.5 * h) {
      // The bound over [t, t1] holds on any part of it, so the chord it allows
      // needs no bound of its own; nor do the vertex's deflectors change: those
      // that can act on the shorter piece are among the longer one's.
      h = 0.999 * fit;
      t1 = t + h;
      break;
    }
    h = 0.5 * h;
    t1 = t + h;
  }
  step_ = std::min(fit, 4.0 * h);
  const auto& ds = ray_.field().deflectors();
  Vec3 p = ray_.ray().at(t1);
  for (std::uint32_t k : ray_.scratch_.active)
    if (ds[k].contains(p)) p = ds[k].transform(p);
  vertex_ = {t1, p};
  ++stats_.pieces;
  return true;
}

}  // namespace deflect
