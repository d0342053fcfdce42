#pragma once
// A sight ray through a deflector field, L(t) = o + t d with unit d, split into
// straight parts (outside every field, where T_all is the identity) and curved
// parts q(t) = T_all(L(t)). Curved parts are flattened into polylines whose
// distance from the true curve is provably below a tolerance (docs/curved-rays.md).
#include <cstdint>
#include <vector>

#include "core/deflector_field.h"
#include "core/tolerance.h"

namespace deflect {

struct RayPart {
  Interval range;
  bool curved = false;
};

struct PolylineVertex {
  double t;  // parameter on the straight sight ray
  Vec3 q;    // T_all(L(t)): the point of the undeformed scene that L(t) shows
};

// Reusable per-thread buffers, so tracing a ray allocates nothing in steady state.
struct CurvedRayScratch {
  struct Crossing {
    std::uint32_t deflector;
    Interval range;
  };
  std::vector<Crossing> crossings;
  std::vector<RayPart> parts;
  // A deflector that can act on the part being flattened, with where the
  // straight ray passes it: closest approach at t = tc, squared half chord
  // a2 = R^2 - (distance at tc)^2 (negative: the line misses the ball).
  struct Candidate {
    std::uint32_t deflector;
    double tc, a2;
    double a, gravity, inv_r4;  // sqrt(a2) (0 if the line misses), |G|, 1 / R^4
    // Where the curve can be inside the ball at all: the earlier candidates
    // move a point by at most the sum of their |G|, so outside this range of t
    // (the line's approach within R + that sum) the deflector is the identity.
    double reach_lo, reach_hi;
  };
  std::vector<Candidate> candidates;
  std::vector<std::uint32_t> closure;
  std::vector<std::uint32_t> active;  // the deflectors that can act on the current piece
  std::vector<std::uint32_t> stamp;   // per deflector: last closure that visited it
  std::uint32_t epoch = 0;
};

// Where something can be hit, for a flattener that feeds ray queries: a chord
// whose curve provably stays clear of every box need not meet the tolerance.
struct TargetBox {
  Vec3 lo, hi;
};

struct FlattenStats {
  std::size_t pieces = 0;
  std::size_t bounds = 0;  // curvature bounds evaluated (trial chords), for the benchmarks
  bool truncated = false;  // the piece budget was hit; the bound may not hold
};

// One ray's flattening budget (a scene's max_pieces_per_ray), spent by its
// curved parts in turn, so thousands of fields along a ray cannot multiply it.
struct PieceBudget {
  std::size_t left;
  bool exhausted = false;

  // The pieces the next part may use: a spent budget still gives one chord,
  // coarse, so the ray goes on.
  std::size_t grant() const { return left > 1 ? left : 1; }
  void spend(const FlattenStats& part) {
    left -= part.pieces < left ? part.pieces : left;
    exhausted = exhausted || part.truncated;
  }
};

class PartFlattener;

class CurvedRay {
 public:
  // Splits `range` of the ray into parts. `ray.direction` must be unit length.
  CurvedRay(const DeflectorField& field, const Ray& ray, Interval range, CurvedRayScratch& scratch);

  const std::vector<RayPart>& parts() const { return scratch_.parts; }
  const Ray& ray() const { return ray_; }
  const DeflectorField& field() const { return field_; }
  Vec3 point(double t) const { return field_.transform(ray_.at(t)); }

  // Appends to `out` the vertices of a polyline through q(t) over the curved
  // part, each chord within `tolerance` of the curve. At most `max_pieces` chords.
  FlattenStats flatten(const RayPart& part, const Tolerance& tolerance, std::size_t max_pieces,
                       std::vector<PolylineVertex>& out) const;

  // A proven bound on |q''| over [t0, t1] within `part`, from local maxima of
  // each deflector's first and second derivatives (docs/curved-rays.md).
  double curvature_bound(const RayPart& part, double t0, double t1) const;

 private:
  friend class PartFlattener;
  void collect_candidates(const RayPart& part) const;
  // The bound over [t0, t1] for the collected candidates; leaves in
  // scratch.active the deflectors that can act there, in index order.
  double piece_bound(double t0, double t1) const;

  const DeflectorField& field_;
  Ray ray_;
  CurvedRayScratch& scratch_;  // holds the parts too: one CurvedRay per scratch at a time
};

// Flattens one curved part chord by chord, from its start: a caller that stops
// at the first hit never pays for the rest of the part. Chords are as long as
// the bound allows, each one checked against the bound over its own range.
// One flattener per CurvedRay at a time: they share its scratch buffers.
//
// With `targets`, the stretches of the part before and after every box (the
// curve's reach allowing for how far the deflectors can move it) are one chord
// each, marked clear: nothing can be hit along them, so the caller need not
// query them. Such polylines are for hit queries only.
class PartFlattener {
 public:
  PartFlattener(const CurvedRay& ray, const RayPart& part, const Tolerance& tolerance, std::size_t max_pieces,
                const std::vector<TargetBox>* targets = nullptr);

  const PolylineVertex& vertex() const { return vertex_; }
  // Moves to the next vertex; false once the part's end was reached.
  bool next();
  // The chord that ends at vertex() misses every target box (and so does the curve there).
  bool clear() const { return clear_; }
  const FlattenStats& stats() const { return stats_; }
  // q(t), walking only the part's candidates for t inside the part.
  Vec3 point(double t) const;

 private:
  Interval near_targets() const;

  const CurvedRay& ray_;
  RayPart part_;
  Tolerance tolerance_;
  std::size_t max_pieces_;
  const std::vector<TargetBox>* targets_;
  double step_;  // the next chord's trial length
  // Where the curve can come near a target at all (the whole part without
  // targets): outside it, one clear chord each side stands for the stretch.
  Interval near_;
  bool clear_ = false;
  PolylineVertex vertex_;
  FlattenStats stats_;
};

}  // namespace deflect
