#pragma once
// A triangle mesh as a Shape, traced through an Embree 3 BVH. The tracer asks
// intersect() for straight parts of sight rays and for each flattened piece of
// a curved part (a short [t0, t1]); Embree's tnear/tfar limit the query to
// that piece, so either costs one rtcIntersect1. Vertex positions live in the
// BVH as floats (Embree's format); the double-precision mesh is kept for
// normals, for point queries and for baking.
#include <embree3/rtcore.h>

#include <mutex>
#include <optional>

#include "geometry/shape.h"
#include "mesh/triangle_mesh.h"

namespace deflect {

class MeshShape final : public Shape {
 public:
  // Builds and commits the BVH once. Throws std::runtime_error if Embree fails
  // and std::invalid_argument for a mesh without triangles or with a
  // coordinate of 1.8e18 or more in magnitude (Embree would skip its triangles).
  explicit MeshShape(TriangleMesh mesh);
  ~MeshShape() override;
  MeshShape(const MeshShape&) = delete;
  MeshShape& operator=(const MeshShape&) = delete;

  // Thread-safe: each call uses its own RTCIntersectContext.
  std::optional<double> intersect(const Ray& ray, Interval range) const override;
  // One Embree query with direction b - a as it is: t along it is the fraction.
  std::optional<double> intersect_segment(const Vec3& a, const Vec3& b, Interval fraction) const override;
  // The same, with the triangle hit and its barycentrics (u, v) as the detail:
  // Embree's hit as it comes, what the others are made from.
  std::optional<ShapeHit> intersect_hit(const Ray& ray, Interval range) const override;
  std::optional<ShapeHit> intersect_segment_hit(const Vec3& a, const Vec3& b, Interval fraction) const override;
  bool takes_segments() const override { return true; }
  // Embree's occlusion query (rtcOccluded1): it stops at the first triangle found.
  bool occludes(const Ray& ray, Interval range) const override;
  bool occludes_segment(const Vec3& a, const Vec3& b, Interval fraction) const override;
  // The interpolated normal of the closest triangle (a point query).
  Vec3 normal(const Vec3& p) const override;
  // The hit triangle's vertex normals, interpolated with the hit's barycentrics.
  Vec3 normal_at(const Ray& ray, double t) const override;
  // The detail's triangle and barycentrics, interpolated: no second query.
  Vec3 normal_for(const HitDetail& detail, const Ray& ray, double t) const override;
  // The detail's triangle, in the double-precision mesh.
  std::optional<std::array<Vec3, 3>> hit_triangle(const HitDetail& detail) const override;
  // The file's colour at the detail's triangle and barycentrics (at the closest point, if the detail names none).
  std::optional<Vec3> color_for(const HitDetail& detail, const Vec3& object_point) const override;
  // Ray-crossing parity (majority of three directions); meaningful for closed meshes.
  bool inside(const Vec3& p) const override;
  Bounds bounds() const override { return bounds_; }
  // Distance to the closest triangle, negative where inside() holds.
  double signed_distance(const Vec3& p) const override;
  // Meshes may be open, so the sign is unreliable: the tracer refines curved
  // hits onto the hit triangle's plane (hit_triangle), or by shrinking chords.
  bool has_signed_distance() const override { return false; }
  // Closed meshes (no edge with an odd number of triangles) have one; worked
  // out at the first call, which only voxelizing makes.
  bool has_inside() const override;

  const TriangleMesh& mesh() const { return mesh_; }
  // Where the BVH's float vertices are: (p - origin) * scale for the mesh's
  // p, origin its centre (float rounding then scales with the mesh's size,
  // not its distance from the world's origin) and scale a power of two, 1
  // unless the mesh is more than about 1e9 across.
  struct BvhFrame {
    Vec3 origin;
    double scale = 1;
  };
  // The committed Embree scene, for benchmarks that call Embree directly, and its frame.
  RTCScene embree_scene() const { return scene_; }
  const BvhFrame& embree_frame() const { return frame_; }

 private:
  struct Closest {
    std::uint32_t triangle;
    double u, v, distance;
  };
  Closest closest(const Vec3& p) const;
  Vec3 interpolated_normal(std::uint32_t triangle, double u, double v) const;

  TriangleMesh mesh_;
  Bounds bounds_;
  BvhFrame frame_;
  RTCScene scene_ = nullptr;
  mutable std::once_flag closed_once_;
  mutable bool closed_ = false;
};

}  // namespace deflect
