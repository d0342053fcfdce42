#include "mesh/mesh_shape.h"

#include <fmt/format.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mesh/closest_point.h"
#include "mesh/embree_device.h"
#include "mesh/mesh_closed.h"

namespace deflect {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

float to_float(double x) { return x >= FLT_MAX ? kInf : static_cast<float>(x); }

// The ray as Embree wants it. The limits are widened by a few float steps each
// way: rounding them to float must not open a gap between consecutive pieces
// of a curved ray; hits are clamped back into the double range afterwards.
// (A multiply rather than std::nextafter: this runs for every query.)
// `frame`: how the BVH's float vertices are placed (MeshShape::BvhFrame). The
// direction is scaled with the positions, so t means what it meant.
void fill_ray(RTCRay& r, const Ray& ray, Interval range, const MeshShape::BvhFrame& frame) {
  constexpr float kWiden = 0x1.0p-22f;  // two float steps, relative
  const float lo = to_float(range.lo), hi = to_float(range.hi);
  r.org_x = static_cast<float>((ray.origin[0] - frame.origin[0]) * frame.scale);
  r.org_y = static_cast<float>((ray.origin[1] - frame.origin[1]) * frame.scale);
  r.org_z = static_cast<float>((ray.origin[2] - frame.origin[2]) * frame.scale);
  r.dir_x = static_cast<float>(ray.direction[0] * frame.scale);
  r.dir_y = static_cast<float>(ray.direction[1] * frame.scale);
  r.dir_z = static_cast<float>(ray.direction[2] * frame.scale);
  r.tnear = lo > 0.0f ? lo - lo * kWiden : 0.0f;  // Embree wants tnear >= 0
  r.tfar = hi + std::abs(hi) * kWiden + FLT_MIN;  // infinity stays infinity
  r.time = 0.0f;
  r.mask = ~0u;
  r.id = 0;
  r.flags = 0;
}

void fill_ray(RTCRayHit& rh, const Ray& ray, Interval range, const MeshShape::BvhFrame& frame) {
  fill_ray(rh.ray, ray, range, frame);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

struct ClosestSearch {
  const TriangleMesh* mesh;
  Vec3 p;
  double scale;  // the BVH's units per scene unit, for the query radius
  std::uint32_t triangle = 0;
  double u = 0, v = 0, distance = std::numeric_limits<double>::infinity();
};

// Embree calls this for every triangle whose box the shrinking query sphere meets.
bool closest_callback(RTCPointQueryFunctionArguments* args) {
  auto& s = *static_cast<ClosestSearch*>(args->userPtr);
  const auto& tri = s.mesh->triangles[args->primID];
  const TrianglePoint c = closest_point_on_triangle(s.p, s.mesh->positions[tri[0]], s.mesh->positions[tri[1]],
                                                    s.mesh->positions[tri[2]]);
  const double d = length(c.point - s.p);
  if (!(d < s.distance)) return false;
  s.triangle = args->primID, s.u = c.u, s.v = c.v, s.distance = d;
  args->query->radius = std::nextafter(static_cast<float>(d * s.scale), kInf);
  return true;
}

}  // namespace

MeshShape::MeshShape(TriangleMesh mesh) : mesh_(std::move(mesh)) {
  if (mesh_.triangles.empty()) throw std::invalid_argument("a mesh needs at least one triangle");
  if (mesh_.normals.size() != mesh_.positions.size())
    throw std::invalid_argument("a mesh needs one normal per vertex");
  if (mesh_.has_colors() && mesh_.colors.size() != mesh_.positions.size())
    throw std::invalid_argument("a mesh with colours needs one per vertex");
  if (mesh_.has_textures()) {
    if (mesh_.texcoords.size() != mesh_.positions.size())
      throw std::invalid_argument("a mesh with texture coordinates needs them for every vertex");
    for (const Vec3& x : mesh_.texcoords)
      if (TriangleMesh::is_color(x) && !(x[2] >= 0 && x[2] < static_cast<double>(mesh_.textures.size())))
        throw std::invalid_argument("a texture coordinate names a texture the mesh does not have");
  }
  // Embree skips, without a word, every triangle with a coordinate at or
  // beyond its FLT_LARGE (1.844e18): such a mesh would load and never be hit.
  // Beyond float range the conversion below would be undefined, too.
  constexpr double kLargest = 1.8e18;
  for (const Vec3& p : mesh_.positions)
    for (int k = 0; k < 3; ++k)
      if (!(std::abs(p[k]) < kLargest))
        throw std::invalid_argument(fmt::format("a vertex lies at ({}, {}, {}), after the transform: a coordinate of "
                                                "1.8e18 or more in magnitude, which Embree cannot trace",
                                                p[0], p[1], p[2]));
  for (const auto& t : mesh_.triangles)  // Embree would read out of bounds
    if (std::max({t[0], t[1], t[2]}) >= mesh_.positions.size())
      throw std::invalid_argument("a mesh triangle names a vertex the mesh does not have");
  const RTCDevice device = embree_device();
  bounds_ = mesh_.bounds();
  // Float vertices relative to the mesh's centre: their rounding then scales
  // with the mesh's size, not with its distance from the world's origin (a
  // unit quad moved to x = 1e7, where floats are 1 apart, lost its shape).
  frame_.origin = (bounds_.lo + bounds_.hi) * 0.5;
  // And scaled down, by a power of two (exact), when the mesh is more than
  // about 1e9 across: Embree's triangle test multiplies three lengths in
  // float, which overflowed for a quad 2e13 across (hits at t = infinity,
  // then an assertion inside Embree). Meshes of ordinary sizes keep scale 1.
  const Vec3 size = bounds_.hi - bounds_.lo;
  const double half = 0.5 * std::max({size[0], size[1], size[2]});
  while (half * frame_.scale > 0x1.0p30) frame_.scale *= 0.5;
  // The BVH holds float vertices, a rounding error away from the doubles.
  const Vec3 pad = splat<3>(1e-6 * (1.0 + length(bounds_.hi - bounds_.lo) +
                                    std::max(length(bounds_.lo), length(bounds_.hi))));
  bounds_.lo = bounds_.lo - pad;
  bounds_.hi = bounds_.hi + pad;

  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh_.positions.size()));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh_.triangles.size()));
  if (!vertices || !indices) {
    rtcReleaseGeometry(geometry);
    check_embree("allocating the mesh buffers");
    throw std::runtime_error("Embree could not allocate the mesh buffers");
  }
  for (std::size_t i = 0; i < mesh_.positions.size(); ++i)
    for (int k = 0; k < 3; ++k)
      vertices[3 * i + k] = static_cast<float>((mesh_.positions[i][k] - frame_.origin[k]) * frame_.scale);
  for (std::size_t i = 0; i < mesh_.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) indices[3 * i + k] = mesh_.triangles[i][k];
  rtcCommitGeometry(geometry);
  scene_ = rtcNewScene(device);
  // Watertight traversal and triangle tests: without it a ray through the
  // edge two triangles share could miss both (a quad's diagonal showed
  // pinholes of background under an orthographic camera).
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);  // the scene holds it now
  rtcCommitScene(scene_);        // once: the mesh never changes afterwards
  try {
    check_embree("building the mesh BVH");
  } catch (...) {
    rtcReleaseScene(scene_);  // the destructor will not run
    throw;
  }
}

MeshShape::~MeshShape() {
  if (scene_) rtcReleaseScene(scene_);
}

// The hot path: one Embree query, nothing allocated, nothing shared written.
std::optional<double> MeshShape::intersect(const Ray& ray, Interval range) const {
  if (const auto hit = intersect_hit(ray, range)) return hit->t;
  return std::nullopt;
}

std::optional<double> MeshShape::intersect_segment(const Vec3& a, const Vec3& b, Interval fraction) const {
  if (const auto hit = intersect_segment_hit(a, b, fraction)) return hit->t;
  return std::nullopt;
}

std::optional<ShapeHit> MeshShape::intersect_segment_hit(const Vec3& a, const Vec3& b, Interval fraction) const {
  const Vec3 chord = b - a;
  if (!(length_squared(chord) > 0)) return std::nullopt;
  // Ray's direction is meant to be unit length, but fill_ray and Embree take
  // it as it is: a segment's fraction is then Embree's own t.
  return intersect_hit({a, chord}, fraction);
}

bool MeshShape::occludes_segment(const Vec3& a, const Vec3& b, Interval fraction) const {
  const Vec3 chord = b - a;
  if (!(length_squared(chord) > 0)) return false;
  return occludes({a, chord}, fraction);  // as intersect_segment: t along b - a is the fraction
}

// The same ray and range as intersect_hit, so the same triangles count.
bool MeshShape::occludes(const Ray& ray, Interval range) const {
  if (range.empty()) return false;
  RTCRay r;
  fill_ray(r, ray, range, frame_);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded1(scene_, &context, &r);
  return r.tfar == -std::numeric_limits<float>::infinity();  // Embree's mark of a hit
}

std::optional<ShapeHit> MeshShape::intersect_hit(const Ray& ray, Interval range) const {
  if (range.empty()) return std::nullopt;
  RTCRayHit rh;
  fill_ray(rh, ray, range, frame_);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(scene_, &context, &rh);
  // (A hit beyond float range would be an overflow inside Embree's test, not a surface.)
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID || !(rh.ray.tfar < kInf)) return std::nullopt;
  return ShapeHit{std::clamp(static_cast<double>(rh.ray.tfar), range.lo, range.hi), {rh.hit.primID, rh.hit.u, rh.hit.v}};
}

Vec3 MeshShape::interpolated_normal(std::uint32_t triangle, double u, double v) const {
  const auto& tri = mesh_.triangles[triangle];
  const Vec3 n = mesh_.normals[tri[0]] * (1 - u - v) + mesh_.normals[tri[1]] * u + mesh_.normals[tri[2]] * v;
  if (length(n) > 1e-12) return normalize(n);
  // Opposing vertex normals cancel (a fold): the face normal is the honest answer.
  const Vec3& a = mesh_.positions[tri[0]];
  return normalize(cross(mesh_.positions[tri[1]] - a, mesh_.positions[tri[2]] - a));
}

MeshShape::Closest MeshShape::closest(const Vec3& p) const {
  ClosestSearch search{&mesh_, p, frame_.scale};
  RTCPointQuery query;
  query.x = static_cast<float>((p[0] - frame_.origin[0]) * frame_.scale);
  query.y = static_cast<float>((p[1] - frame_.origin[1]) * frame_.scale);
  query.z = static_cast<float>((p[2] - frame_.origin[2]) * frame_.scale);
  query.time = 0.0f;
  query.radius = kInf;
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(scene_, &query, &context, closest_callback, &search);
  return {search.triangle, search.u, search.v, search.distance};
}

Vec3 MeshShape::normal(const Vec3& p) const {
  const Closest c = closest(p);
  return interpolated_normal(c.triangle, c.u, c.v);
}

Vec3 MeshShape::normal_at(const Ray& ray, double t) const {
  // Find the triangle again from the ray: a window around t wide enough for
  // float rounding of the BVH, narrow enough not to reach another surface.
  const double w = 1e-5 * (1.0 + std::abs(t) + length(ray.origin));
  if (auto hit = intersect_hit(ray, {std::max(0.0, t - w), t + w}))
    return interpolated_normal(hit->detail.primitive, hit->detail.u, hit->detail.v);
  return normal(ray.at(t));  // grazing: the closest triangle says it instead
}

Vec3 MeshShape::normal_for(const HitDetail& detail, const Ray& ray, double t) const {
  if (detail.primitive < mesh_.triangles.size()) return interpolated_normal(detail.primitive, detail.u, detail.v);
  return normal_at(ray, t);
}

std::optional<std::array<Vec3, 3>> MeshShape::hit_triangle(const HitDetail& detail) const {
  if (detail.primitive >= mesh_.triangles.size()) return std::nullopt;
  const auto& tri = mesh_.triangles[detail.primitive];
  return std::array<Vec3, 3>{mesh_.positions[tri[0]], mesh_.positions[tri[1]], mesh_.positions[tri[2]]};
}

std::optional<Vec3> MeshShape::color_for(const HitDetail& detail, const Vec3& object_point) const {
  if (!mesh_.has_colors() && !mesh_.has_textures()) return std::nullopt;
  if (detail.primitive < mesh_.triangles.size()) return mesh_.surface_color(detail.primitive, detail.u, detail.v);
  const Closest c = closest(object_point);
  return mesh_.surface_color(c.triangle, c.u, c.v);
}

bool MeshShape::inside(const Vec3& p) const {
  // Directions that no axis-aligned or diagonal edge lies along.
  static const Vec3 kDirections[3] = {normalize(Vec3{{0.5381, 0.6729, 0.5077}}),
                                      normalize(Vec3{{-0.7433, 0.2281, 0.6289}}),
                                      normalize(Vec3{{0.1937, -0.8417, 0.5041}})};
  // Measured from the mesh's centre, as its BVH is: from the world's origin
  // a step past each crossing would grow with the mesh's distance and skip
  // the next crossing of a small mesh far out.
  const double step = 1e-6 * (1.0 + length(p - frame_.origin) + length(bounds_.hi - bounds_.lo));
  int votes = 0;
  for (const Vec3& d : kDirections) {
    int crossings = 0;
    double t0 = 0;
    while (crossings < 1'000'000) {
      const auto hit = intersect_hit({p, d}, {t0, std::numeric_limits<double>::infinity()});
      if (!hit) break;
      ++crossings;
      t0 = hit->t + step;
    }
    votes += crossings & 1;
  }
  return votes >= 2;
}

bool MeshShape::has_inside() const {
  std::call_once(closed_once_, [&] { closed_ = open_edge_count(mesh_) == 0; });
  return closed_;
}

double MeshShape::signed_distance(const Vec3& p) const {
  const double d = closest(p).distance;
  return inside(p) ? -d : d;
}

}  // namespace deflect
