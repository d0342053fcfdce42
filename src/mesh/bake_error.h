#pragma once
// Where the baker must refine: does T_all^-1 bend a flat edge or triangle of
// the undeformed mesh by more than the tolerance? Both tests look only at the
// piece's own corners (positions in the undeformed mesh, and T^-1 of them),
// so every triangle sharing an edge reaches the same verdict on it.
#include "core/deflector_field.h"
#include "mesh/bake.h"

namespace deflect {

class DeformationError {
 public:
  DeformationError(const DeflectorField& field, const BakeSettings& settings) : field_(field), settings_(settings) {}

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
};

}  // namespace deflect
