#pragma once
// A sight ray through a deflector field, L(t) = o + t d with unit d, split into
// straight parts (outside every field, where T_all is the identity) and curved
// parts q(t) = T_all(L(t)). Curved parts are flattened into polylines whose
// distance from the true curve is provably below a tolerance (docs/deflectors.md).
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
  std::vector<std::uint32_t> candidates;
  std::vector<std::uint32_t> stamp;  // per deflector: last closure that visited it
  std::uint32_t epoch = 0;
  struct Pending {
    double t0, t1;
    int depth;
  };
  std::vector<Pending> stack;
};

struct FlattenStats {
  std::size_t pieces = 0;
  bool truncated = false;  // the piece budget was hit; the bound may not hold
};

class CurvedRay {
 public:
  // Splits `range` of the ray into parts. `ray.direction` must be unit length.
  CurvedRay(const DeflectorField& field, const Ray& ray, Interval range, CurvedRayScratch& scratch);

  const std::vector<RayPart>& parts() const { return parts_; }
  const Ray& ray() const { return ray_; }
  Vec3 point(double t) const { return field_.transform(ray_.at(t)); }

  // Appends to `out` the vertices of a polyline through q(t) over the curved
  // part, each chord within `tolerance` of the curve. At most `max_pieces` chords.
  FlattenStats flatten(const RayPart& part, const Tolerance& tolerance, std::size_t max_pieces,
                       std::vector<PolylineVertex>& out) const;

  // A proven bound on |q''| over [t0, t1], from local maxima of each deflector's
  // first and second derivatives over a ball holding the image of the segment.
  double curvature_bound(double t0, double t1) const;

 private:
  void collect_candidates(const RayPart& part) const;

  const DeflectorField& field_;
  Ray ray_;
  CurvedRayScratch& scratch_;
  std::vector<RayPart> parts_;
};

}  // namespace deflect
