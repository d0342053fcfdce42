#include "mesh/mesh_transform.h"

#include <cmath>
#include <numbers>

namespace deflect {
namespace {

// Rotation by `degrees` about coordinate axis `axis` (0 = x, 1 = y, 2 = z).
Mat3 axis_rotation(int axis, double degrees) {
  // Whole turns first: any finite angle is a rotation, and 1e308 degrees
  // times pi / 180 would overflow to infinity (a NaN matrix).
  const double a = std::fmod(degrees, 360.0) * std::numbers::pi / 180.0, c = std::cos(a), s = std::sin(a);
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;  // the plane it turns: i towards j
  Mat3 r = Mat3::identity();
  r(i, i) = c;
  r(i, j) = -s;
  r(j, i) = s;
  r(j, j) = c;
  return r;
}

}  // namespace

Mat3 MeshTransform::rotation() const {
  return axis_rotation(2, rotate_degrees[2]) * axis_rotation(1, rotate_degrees[1]) *
         axis_rotation(0, rotate_degrees[0]);
}

Vec3 MeshTransform::point(const Vec3& p) const { return rotation() * hadamard(scale, p) + translate; }

Vec3 MeshTransform::normal(const Vec3& n) const {
  return normalize(rotation() * Vec3{{n[0] / scale[0], n[1] / scale[1], n[2] / scale[2]}});
}

void apply_transform(TriangleMesh& mesh, const MeshTransform& transform) {
  const Mat3 r = transform.rotation();
  const Vec3 inv{{1 / transform.scale[0], 1 / transform.scale[1], 1 / transform.scale[2]}};
  for (Vec3& p : mesh.positions) p = r * hadamard(transform.scale, p) + transform.translate;
  for (Vec3& n : mesh.normals) n = normalize(r * hadamard(inv, n));
  // A mirroring scale turns the triangles inside out; swap two corners so the
  // winding still agrees with the normals.
  if (transform.scale[0] * transform.scale[1] * transform.scale[2] < 0)
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

}  // namespace deflect
