#include "render/tracer.h"

#include <algorithm>
#include <cmath>

namespace deflect {
namespace {

// The fraction of a chord queried: a sliver of overlap with its neighbours,
// so a hit exactly on a shared vertex is not lost.
constexpr Interval kChordFraction{-1e-12, 1 + 1e-12};

// Whether the box [lo, hi] around a chord misses an object's box: a chord is
// short, so this rejects about as much as the slab test, without its divisions.
bool boxes_apart(const Vec3& lo, const Vec3& hi, const Bounds& box) {
  return lo[0] > box.hi[0] || lo[1] > box.hi[1] || lo[2] > box.hi[2] || hi[0] < box.lo[0] || hi[1] < box.lo[1] ||
         hi[2] < box.lo[2];
}

// The two walks below are forced inline into their callers: they run for every
// chord of every curved ray, and as out-of-line calls they cost 0.7% of the
// deflected large_mesh frame's instructions.
//
// The objects the chord from a to b may meet (boxes_apart), each handed to
// ask(i, shape, unit) until it returns true: unit is null for shapes that take
// the segment as it is (meshes), else the chord's unit ray, worked out once,
// for the first shape that needs it (a degenerate chord ends the walk there).
template <typename Ask>
inline __attribute__((always_inline)) void for_each_chord_object(const std::vector<SceneObject>& objects,
                                                                  const std::vector<Bounds>& bounds,
                                                                  const std::vector<char>& segments, const Vec3& a,
                                                                  const Vec3& b, Ask&& ask) {
  const Vec3 lo = min(a, b), hi = max(a, b);
  std::optional<UnitSegment> unit;
  for (std::uint32_t i = 0; i < objects.size(); ++i) {
    if (boxes_apart(lo, hi, bounds[i])) continue;
    if (!segments[i]) {
      if (!unit) unit = UnitSegment::of(a, b);
      if (!(unit->length > 0)) return;
    }
    if (ask(i, *objects[i].shape, segments[i] ? nullptr : &*unit)) return;
  }
}

// The chords of a curved part, made one at a time, each that comes near an
// object's box handed to visit(curve, a, b) until it returns true (so the part
// beyond is never flattened); the flattening is spent from the budget.
template <typename Visit>
inline __attribute__((always_inline)) void for_each_near_chord(const CurvedRay& curved, const RayPart& part, const Tolerance& tolerance,
                         const std::vector<TargetBox>& targets, PieceBudget& budget, Visit&& visit) {
  PartFlattener curve(curved, part, tolerance, budget.grant(), &targets);
  for (PolylineVertex a = curve.vertex(); curve.next(); a = curve.vertex()) {
    if (curve.clear()) continue;  // no object's box comes near this stretch of the curve
    if (visit(curve, a, curve.vertex())) break;
  }
  budget.spend(curve.stats());
}

}  // namespace

Tracer::Tracer(const Scene& scene) : scene_(scene) {
  targets_.reserve(scene_.objects.size());
  for (const SceneObject& o : scene_.objects) {
    // The shapes' own boxes, taken here: a scene built in code has nothing
    // else to forget (an object left with an empty box vanished wherever a
    // deflector bent the rays that met it).
    bounds_.push_back(o.shape->bounds());
    targets_.push_back({bounds_.back().lo, bounds_.back().hi});
    segments_.push_back(o.shape->takes_segments());
  }
}

std::optional<ObjectHit> Tracer::intersect_objects(const Ray& ray, Interval range) const {
  std::optional<ObjectHit> best;
  for (std::uint32_t i = 0; i < scene_.objects.size(); ++i) {
    const SceneObject& o = scene_.objects[i];
    // The box only rejects; the shape gets the full range, since its own
    // arithmetic may place a hit a rounding error outside the clipped one.
    if (bounds_[i].clip(ray, range).empty()) continue;
    if (auto hit = o.shape->intersect_hit(ray, range)) {
      best = ObjectHit{hit->t, i, hit->detail};
      range.hi = hit->t;
    }
  }
  return best;
}

namespace {

SurfaceHit straight_surface_hit(const Ray& ray, const ObjectHit& hit) {
  const Vec3 p = ray.at(hit.t);
  return SurfaceHit{hit.t, hit.object, p, p, ray.direction, false, hit.detail};
}

}  // namespace

std::optional<SurfaceHit> Tracer::first_hit_straight(const Ray& ray, Interval range) const {
  auto hit = intersect_objects(ray, range);
  if (!hit) return std::nullopt;
  return straight_surface_hit(ray, *hit);
}

std::optional<SurfaceHit> Tracer::first_hit(const Ray& ray, Interval range, const Tolerance& tolerance,
                                            TraceScratch& scratch) const {
  if (scene_.field.empty()) return first_hit_straight(ray, range);
  const CurvedRay curved(scene_.field, ray, range, scratch.curved);
  PieceBudget budget{scene_.max_pieces_per_ray};
  std::optional<SurfaceHit> found;
  for (const RayPart& part : curved.parts()) {
    if (part.curved) {
      if ((found = hit_on_curved_part(curved, part, tolerance, budget))) break;
      continue;
    }
    if (auto hit = intersect_objects(ray, part.range)) {
      found = straight_surface_hit(ray, *hit);
      break;
    }
  }
  if (budget.exhausted) truncated_.fetch_add(1, std::memory_order_relaxed);
  return found;
}

bool Tracer::occluded(const Ray& ray, Interval range, const Tolerance& tolerance, TraceScratch& scratch) const {
  if (scene_.field.empty()) return straight_blocked(ray, range);
  const CurvedRay curved(scene_.field, ray, range, scratch.curved);
  PieceBudget budget{scene_.max_pieces_per_ray};
  bool blocked = false;
  for (const RayPart& part : curved.parts())
    if (part.curved ? curved_part_blocked(curved, part, tolerance, budget) : straight_blocked(ray, part.range)) {
      blocked = true;
      break;
    }
  if (budget.exhausted) truncated_.fetch_add(1, std::memory_order_relaxed);
  return blocked;
}

// intersect_objects(ray, range).has_value(), asking each shape only whether it is hit.
bool Tracer::straight_blocked(const Ray& ray, Interval range) const {
  for (std::size_t i = 0; i < scene_.objects.size(); ++i)
    if (!bounds_[i].clip(ray, range).empty() && scene_.objects[i].shape->occludes(ray, range)) return true;
  return false;
}

// intersect_chord(a, b, fraction).has_value(), the same way.
bool Tracer::chord_blocked(const Vec3& a, const Vec3& b, Interval fraction) const {
  bool blocked = false;
  for_each_chord_object(scene_.objects, bounds_, segments_, a, b, [&](std::uint32_t, const Shape& shape, const UnitSegment* unit) {
    return blocked = unit ? unit->occludes(shape, fraction) : shape.occludes_segment(a, b, fraction);
  });
  return blocked;
}

// hit_on_curved_part's chords, up to the first that meets anything.
bool Tracer::curved_part_blocked(const CurvedRay& curved, const RayPart& part, const Tolerance& tolerance,
                                 PieceBudget& budget) const {
  bool blocked = false;
  for_each_near_chord(curved, part, tolerance, targets_, budget,
                      [&](const PartFlattener&, const PolylineVertex& a, const PolylineVertex& b) {
                        return blocked = chord_blocked(a.q, b.q, kChordFraction);
                      });
  return blocked;
}

// intersect_objects for a chord from a to b, over the objects it may meet
// (for_each_chord_object): the nearest hit so far bounds the later queries.
std::optional<ObjectHit> Tracer::intersect_chord(const Vec3& a, const Vec3& b, Interval fraction) const {
  std::optional<ObjectHit> best;
  for_each_chord_object(scene_.objects, bounds_, segments_, a, b,
                        [&](std::uint32_t i, const Shape& shape, const UnitSegment* unit) {
                          if (unit) {
                            if (const auto s = unit->intersect(shape, fraction)) {
                              best = ObjectHit{*s, i, {}};
                              fraction.hi = *s;
                            }
                          } else if (const auto hit = shape.intersect_segment_hit(a, b, fraction)) {
                            best = ObjectHit{hit->t, i, hit->detail};
                            fraction.hi = hit->t;
                          }
                          return false;
                        });
  return best;
}

std::optional<SurfaceHit> Tracer::hit_on_curved_part(const CurvedRay& curved, const RayPart& part,
                                                     const Tolerance& tolerance, PieceBudget& budget) const {
  std::optional<SurfaceHit> result;
  for_each_near_chord(curved, part, tolerance, targets_, budget,
                      [&](const PartFlattener& curve, const PolylineVertex& a, const PolylineVertex& b) {
                        const auto hit = intersect_chord(a.q, b.q, kChordFraction);
                        if (!hit) return false;
                        const Vec3 direction = normalize(b.q - a.q);
                        const double s = std::clamp(hit->t, 0.0, 1.0);
                        HitDetail detail = hit->detail;
                        double t = refine_on_curve(curve, hit->object, a.t + s * (b.t - a.t), a.t, b.t, detail);
                        t = std::clamp(t, part.range.lo, part.range.hi);
                        // The curve's direction at the hit, for shapes that re-derive their normal from a ray.
                        const double dt = 1e-7 * (b.t - a.t) + 1e-12;
                        Vec3 tangent = normalize(curve.point(t + dt) - curve.point(t - dt));
                        if (!(length(tangent) > 0.5)) tangent = direction;
                        result = SurfaceHit{t, hit->object, curved.ray().at(t), curve.point(t), tangent, true, detail};
                        return true;
                      });
  return result;
}

namespace {

// A root of f in [lo, hi], where f(lo) = f_lo and f(hi) = f_hi differ in sign,
// by the Illinois variant of regula falsi, to about 1e-13 of the parameter.
template <typename F>
double illinois_root(F&& f, double lo, double hi, double f_lo, double f_hi) {
  int side = 0;
  for (int it = 0; it < 100 && hi - lo > 1e-13 * (1.0 + std::abs(lo)); ++it) {
    const double m = f_lo == f_hi ? 0.5 * (lo + hi) : (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    const double mid = (m > lo && m < hi) ? m : 0.5 * (lo + hi);
    const double f_mid = f(mid);
    if (f_mid == 0) return mid;
    if ((f_mid > 0) == (f_lo > 0)) {
      lo = mid, f_lo = f_mid;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = mid, f_hi = f_mid;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}

// Barycentrics (u, v) of p projected into the triangle (a, b, c): p ~ a + u (b - a) + v (c - a).
std::array<double, 2> barycentrics(const std::array<Vec3, 3>& tri, const Vec3& p) {
  const Vec3 e1 = tri[1] - tri[0], e2 = tri[2] - tri[0], d = p - tri[0];
  const double d11 = dot(e1, e1), d12 = dot(e1, e2), d22 = dot(e2, e2), d1 = dot(d, e1), d2 = dot(d, e2);
  const double det = d11 * d22 - d12 * d12;
  return {(d22 * d1 - d12 * d2) / det, (d11 * d2 - d12 * d1) / det};
}

// Where the curve crosses the plane of the triangle `tri` between t0 and t1,
// if it does so inside the triangle (up to rounding at its edges); `detail`
// then takes the crossing's barycentrics.
std::optional<double> refine_on_triangle(const PartFlattener& curve, const std::array<Vec3, 3>& tri, double t0,
                                         double t1, HitDetail& detail) {
  const Vec3 n = cross(tri[1] - tri[0], tri[2] - tri[0]);
  const auto f = [&](double u) { return dot(n, curve.point(u) - tri[0]); };
  const double f0 = f(t0), f1 = f(t1);
  if ((f0 > 0) == (f1 > 0)) return std::nullopt;
  const double root = illinois_root(f, t0, t1, f0, f1);
  const auto [u, v] = barycentrics(tri, curve.point(root));
  constexpr double kEdge = 1e-9;
  if (!(u >= -kEdge && v >= -kEdge && u + v <= 1 + kEdge)) return std::nullopt;
  detail.u = std::clamp(u, 0.0, 1.0), detail.v = std::clamp(v, 0.0, 1.0 - detail.u);
  return root;
}

// Whether a crossing of the curve at t on the triangle `detail` names may
// come after one the chord missed: where the curve runs nearly along the
// triangle (within about 14 degrees), or leaves the surface (against its
// normals) where it must have entered it on the way: a closed mesh, from a
// chord that starts outside it; an open one (which has no inside to test),
// at less than about 49 degrees from the triangle, for a missed dip comes from a
// curve that runs along the surface, while a back face seen head-on (a wall
// from behind, a room from inside) is simply a hit, and common.
bool may_follow_a_missed_crossing(const PartFlattener& curve, const Shape& shape, const HitDetail& detail, double t,
                                  double t0, double window) {
  const auto tri = shape.hit_triangle(detail);
  if (!tri) return false;
  const double dt = 1e-7 * window + 1e-12;
  const Vec3 tangent = curve.point(t + dt) - curve.point(t - dt);
  const Vec3 n = cross((*tri)[1] - (*tri)[0], (*tri)[2] - (*tri)[0]);
  const double steepness = std::abs(dot(tangent, n)) / (length(tangent) * length(n));
  if (!(steepness >= 0.25)) return true;
  if (!(dot(tangent, shape.normal_for(detail, Ray{}, 0.0)) > 0)) return false;
  return shape.has_inside() ? !shape.inside(curve.point(t0)) : steepness < 0.75;
}

}  // namespace

// The first place in [lo, hi] where the true curve meets the triangles, along
// chords of the curve itself a sixteenth as long as the window (1/64 of
// the error of the chord that covers it) and two rounds more inside the
// first that meets them; then onto the crossing itself, as refine_on_curve does.
std::optional<double> Tracer::first_crossing_on_curve(const PartFlattener& curve, const Shape& shape, double lo,
                                                      double hi, HitDetail& detail) const {
  constexpr int kPieces = 16;
  for (int round = 0; round < 3; ++round) {
    const double h = (hi - lo) / kPieces;
    bool met = false;
    Vec3 a = curve.point(lo);
    for (int k = 0; k < kPieces && !met; ++k) {
      const double u = k + 1 == kPieces ? hi : lo + (k + 1) * h;
      const Vec3 b = curve.point(u);
      if (const auto hit = shape.intersect_segment_hit(a, b, {0.0, 1.0})) {
        detail = hit->detail;
        lo = lo + k * h, hi = u;
        met = true;
      }
      a = b;
    }
    if (!met) return round == 0 ? std::nullopt : std::optional<double>(0.5 * (lo + hi));
  }
  if (const auto tri = shape.hit_triangle(detail)) {
    HitDetail on_plane = detail;
    if (const auto root = refine_on_triangle(curve, *tri, lo, hi, on_plane)) {
      detail = on_plane;
      return *root;
    }
  }
  return 0.5 * (lo + hi);
}

// The chord hit is within the tolerance of the curve; move it onto the curve.
// Shapes with a signed distance: its root along q(t) nearest the chord's
// estimate t, in a bracket grown from t until the sign changes across it (a
// piece can cross a surface more than twice, a torus's or a union's: its ends
// could bracket a later crossing, even a hidden one; and a clipped quadric's
// distance changes sign at the clip box, which is no surface). Triangles (meshes): where the curve crosses
// the plane of the triangle the chord hit, if that crossing lies in the
// triangle; else, near an edge, ever shorter chords (refine_by_chords).
// Without a sign change the chord estimate stands: it is within tolerance.
double Tracer::refine_on_curve(const PartFlattener& curve, std::uint32_t object, double t, double t0, double t1,
                               HitDetail& detail) const {
  const Shape& shape = *scene_.objects[object].shape;
  if (!shape.has_signed_distance()) {
    bool on_surface = false;
    double found = t;
    if (const auto tri = shape.hit_triangle(detail)) {
      HitDetail on_plane = detail;
      if (const auto root = refine_on_triangle(curve, *tri, t0, t1, on_plane)) {
        found = *root, detail = on_plane, on_surface = true;
      }
    }
    if (!on_surface) found = refine_by_chords(curve, shape, t, t1 - t0, detail, on_surface);
    // A chord that runs along the surface, within the tolerance of it for a
    // long stretch, may meet it far from where the curve first does: the
    // curve can dip in earlier and leave where the chord met it (then the
    // shading point lay inside and every shadow ray was blocked), or cross
    // nowhere near the chord's crossing. There the first crossing is looked
    // for along short chords of the curve itself.
    if (!on_surface || may_follow_a_missed_crossing(curve, shape, detail, found, t0, t1 - t0)) {
      HitDetail first = detail;
      if (const auto earlier = first_crossing_on_curve(curve, shape, t0, on_surface ? found : t1, first)) {
        detail = first;
        return *earlier;
      }
    }
    return found;
  }
  const auto f = [&](double u) { return shape.signed_distance(curve.point(u)); };
  const double f_t = f(t);
  if (f_t == 0) return t;
  // The crossing may lie either side of t (an entry or, from inside, an
  // exit); at equal reach the earlier one is the first hit.
  const bool positive = f_t > 0;
  for (double w = (t1 - t0) / 64; w > 0;) {
    const double lo = std::max(t0, t - w), hi = std::min(t1, t + w);
    const double f_lo = lo < t ? f(lo) : f_t;
    if ((f_lo > 0) != positive) return illinois_root(f, lo, t, f_lo, f_t);
    const double f_hi = hi > t ? f(hi) : f_t;
    if ((f_hi > 0) != positive) return illinois_root(f, t, hi, f_t, f_hi);
    if (lo == t0 && hi == t1) break;
    w *= 4;
  }
  return t;  // no crossing on the curve beside the estimate: it stands (within the tolerance)
}

// For shapes without a reliable inside/outside (open meshes): intersect the shape
// along ever shorter chords of the true curve centred on the current estimate.
// A chord of length 2w strays about w^2 |q''| / 2 from the curve, so shrinking w
// eightfold per round quickly reaches the curve. The first chord is a quarter of
// the flattening chord (a sixteenth of its error); only if it misses the shape
// (a grazing hit, far along the curve from the estimate) is the whole chord's
// width tried. Each round's error is then about 64 times the next one's, and a
// round moves the estimate by about the previous round's error: so from the
// second round on, a move under 64e-6 of the parameter leaves an error of about
// 1e-6 of it, far below what the shapes' float arithmetic resolves: stop there
// (a further round would only confirm it).
double Tracer::refine_by_chords(const PartFlattener& curve, const Shape& shape, double t, double window,
                                HitDetail& detail, bool& met) const {
  const auto along = [&](double at, double w) -> std::optional<double> {
    const auto s = shape.intersect_segment_hit(curve.point(at - w), curve.point(at + w), {0.0, 1.0});
    if (!s) return std::nullopt;
    detail = s->detail;
    return (at - w) + s->t * (2 * w);
  };
  double w = 0.125 * window;
  for (int round = 0; round < 12 && w > 1e-12 * (1.0 + std::abs(t)); ++round) {
    auto moved = along(t, w);
    if (!moved && round == 0) moved = along(t, w = 0.5 * window);
    if (!moved) break;  // the estimate stands: it is within the flattening tolerance
    const bool settled = round >= 1 && std::abs(*moved - t) < 64e-6 * (1.0 + std::abs(t));
    t = *moved;
    if (settled) {
      met = true;
      break;
    }
    w *= 0.125;
  }
  return t;
}

}  // namespace deflect
