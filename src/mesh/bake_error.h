#pragma once
// Where the baker must refine: does T_all^-1 bend a flat edge or triangle of
// the undeformed mesh by more than the tolerance? Both tests look only at the
// piece's own corners (positions in the undeformed mesh, and T^-1 of them),
// so every triangle sharing an edge reaches the same verdict on it.
//
// A field counts as near a piece where it meets the piece itself, and also
// where it can meet what later fields make of it: T^-1 applies T_n^-1 first,
// and a small field sitting on the surface as a big later field lifts it never
// touches the undeformed mesh (such a bump was missed, 1.9 times the tolerance
// off). A point moved by later fields on its way into field i went through a
// chain of overlapping fields, each moving it by at most its |G|; so field i
// is near a piece within R_i + D_i of C_i (D_i: the largest sum of |G| along
// such a chain) that also meets a later field of the same overlapping group,
// itself within that reach.
#include <cstdint>
#include <vector>

#include "core/ball_bvh.h"
#include "core/deflector_field.h"
#include "mesh/bake.h"

namespace deflect {

class DeformationError {
 public:
  DeformationError(const DeflectorField& field, const BakeSettings& settings);

  // p*: corners in the undeformed mesh; b*: T^-1 of them (their baked positions).
  bool edge_needs_split(const Vec3& pa, const Vec3& pb, const Vec3& ba, const Vec3& bb) const;
  bool triangle_needs_split(const Vec3& pa, const Vec3& pb, const Vec3& pc, const Vec3& ba, const Vec3& bb,
                            const Vec3& bc) const;
  // Whether any field reaches the box (T^-1 is the identity on pieces outside every field).
  bool reaches(const Vec3& lo, const Vec3& hi) const;

 private:
  // The smallest radius among the fields within reach of the piece (infinity: none).
  template <typename Distance>
  double smallest_field_near(const Vec3& lo, const Vec3& hi, const Distance& distance_to) const;
  double allowed(const Vec3& baked_point) const;
  double error(const Vec3& original, const Vec3& interpolated_baked) const;

  const DeflectorField& field_;
  BakeSettings settings_;
  // Per field: D_i (0 for a field no later one overlaps) and its overlapping group.
  std::vector<double> carried_;
  std::vector<std::uint32_t> group_;
  // The fields with D_i > 0, as balls of radius R_i + D_i; reach_field_ maps them back.
  BallBVH<3> reach_;
  std::vector<std::uint32_t> reach_field_;
};

}  // namespace deflect
