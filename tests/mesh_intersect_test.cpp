// MeshShape against answers computed here: brute-force ray-triangle tests over
// every triangle, hand-interpolated normals, occlusion with a sphere both ways
// (straight and through deflectors), and concurrent queries.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <random>

#include "geometry/box.h"
#include "geometry/sphere.h"
#include "mesh/mesh_primitives.h"
#include "mesh/mesh_shape.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/tracer.h"

namespace deflect {
namespace {

// Moller-Trumbore in double, written out here: t of the hit or nothing.
std::optional<double> ray_triangle(const Ray& ray, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a, p = cross(ray.direction, e2);
  const double det = dot(e1, p);
  if (std::abs(det) < 1e-14) return std::nullopt;
  const Vec3 s = ray.origin - a;
  const double u = dot(s, p) / det;
  if (u < 0 || u > 1) return std::nullopt;
  const Vec3 q = cross(s, e1);
  const double v = dot(ray.direction, q) / det;
  if (v < 0 || u + v > 1) return std::nullopt;
  return dot(e2, q) / det;
}

// The brute-force first hit on [lo, hi], and how close the ray passes to any
// triangle's edge near that hit (float BVH vertices may decide those either way).
struct Reference {
  std::optional<double> t;
  bool ambiguous = false;
};
Reference brute_force(const TriangleMesh& m, const Ray& ray, double lo, double hi) {
  Reference r;
  for (const auto& tri : m.triangles) {
    const Vec3 &a = m.positions[tri[0]], &b = m.positions[tri[1]], &c = m.positions[tri[2]];
    const auto t = ray_triangle(ray, a, b, c);
    if (t && *t >= lo && *t <= hi && (!r.t || *t < *r.t)) r.t = t;
  }
  // Ambiguous: a hit within float rounding of an edge, or of the range's ends.
  for (const auto& tri : m.triangles) {
    const Vec3 &a = m.positions[tri[0]], &b = m.positions[tri[1]], &c = m.positions[tri[2]];
    const Vec3 n = normalize(cross(b - a, c - a));
    const double dn = dot(ray.direction, n);
    if (std::abs(dn) < 1e-3) continue;
    const double t = dot(a - ray.origin, n) / dn;
    const Vec3 p = ray.at(t);
    const Vec3 e[3][2] = {{a, b}, {b, c}, {c, a}};
    for (const auto& [x, y] : e) {
      const Vec3 d = y - x;
      const double s = std::clamp(dot(p - x, d) / length_squared(d), 0.0, 1.0);
      if (length(x + d * s - p) < 1e-5) r.ambiguous = true;
    }
    if (std::abs(t - lo) < 1e-5 || std::abs(t - hi) < 1e-5) r.ambiguous = true;
  }
  return r;
}

// A closed sphere and a few loose triangles at odd angles.
TriangleMesh test_mesh() {
  TriangleMesh m = icosphere({{0.2, -0.1, 0.3}}, 0.8, 2);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int k = 0; k < 12; ++k) {
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    for (int c = 0; c < 3; ++c) {
      m.positions.push_back({{u(rng), u(rng), u(rng)}});
      m.normals.push_back({{0, 0, 1}});
    }
    m.triangles.push_back({base, base + 1, base + 2});
  }
  return m;
}

TEST(MeshIntersect, MatchesBruteForceRayTriangleTests) {
  const TriangleMesh reference = test_mesh();
  const MeshShape shape(reference);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), len(0.05, 4);
  int hits = 0, compared = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec3 origin{{3 * u(rng), 3 * u(rng), 3 * u(rng)}};
    const Vec3 target{{u(rng), u(rng), u(rng)}};
    const Ray ray{origin, normalize(target - origin)};
    // Whole rays and short pieces, as the tracer asks for both.
    const double lo = k % 2 ? 0.0 : len(rng), hi = k % 2 ? 1e30 : lo + len(rng);
    const Reference ref = brute_force(reference, ray, lo, hi);
    if (ref.ambiguous) continue;
    ++compared;
    const auto got = shape.intersect(ray, {lo, hi});
    ASSERT_EQ(got.has_value(), ref.t.has_value()) << "ray " << k;
    // Shadow rays' any-hit query (rtcOccluded1) on the same ray and range.
    ASSERT_EQ(shape.occludes(ray, {lo, hi}), ref.t.has_value()) << "ray " << k;
    if (!got) continue;
    ++hits;
    // Embree takes the ray in floats: its origin's rounding (a few 1e-7 at
    // |o| up to 5) moves the hit along the ray, more so at grazing angles.
    EXPECT_NEAR(*got, *ref.t, 2e-6 * (1 + *ref.t + length(origin))) << "ray " << k;
    EXPECT_GE(*got, lo);
    EXPECT_LE(*got, hi);
  }
  EXPECT_GT(compared, 3500);
  EXPECT_GT(hits, 1000);
}

// Chords go to Embree as segments, direction b - a unnormalised: the fraction
// agrees with the brute force along the unit ray, and with the default
// (normalising) Shape::intersect_segment.
TEST(MeshIntersect, SegmentsMatchBruteForceAndTheNormalisedQuery) {
  const TriangleMesh reference = test_mesh();
  const MeshShape shape(reference);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1, 1), len(0.002, 3);
  int hits = 0, compared = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec3 a{{1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng)}};
    const Vec3 b = a + Vec3{{u(rng), u(rng), u(rng)}} * len(rng);
    const double l = length(b - a);
    const Reference ref = brute_force(reference, {a, (b - a) / l}, 0.0, l);
    if (ref.ambiguous) continue;
    ++compared;
    const auto got = shape.intersect_segment(a, b, {0.0, 1.0});
    const auto normalised = shape.Shape::intersect_segment(a, b, {0.0, 1.0});
    ASSERT_EQ(got.has_value(), ref.t.has_value()) << "segment " << k;
    ASSERT_EQ(normalised.has_value(), ref.t.has_value()) << "segment " << k;
    ASSERT_EQ(shape.occludes_segment(a, b, {0.0, 1.0}), ref.t.has_value()) << "segment " << k;
    if (!got) continue;
    ++hits;
    EXPECT_NEAR(*got * l, *ref.t, 2e-6 * (1 + *ref.t)) << "segment " << k;
    EXPECT_NEAR(*got, *normalised, 2e-6 * (1 + 1 / l)) << "segment " << k;
    EXPECT_GE(*got, 0.0);
    EXPECT_LE(*got, 1.0);
  }
  EXPECT_FALSE(shape.intersect_segment({{0.2, -0.1, 0.3}}, {{0.2, -0.1, 0.3}}, {0.0, 1.0}).has_value());
  EXPECT_FALSE(shape.occludes_segment({{0.2, -0.1, 0.3}}, {{0.2, -0.1, 0.3}}, {0.0, 1.0}));
  EXPECT_FALSE(shape.occludes({{{0.2, -0.1, 3}}, {{0, 0, -1}}}, {2.0, 1.0}));  // an empty range meets nothing
  EXPECT_GT(compared, 3500);
  EXPECT_GT(hits, 500);
}

TEST(MeshIntersect, NormalIsInterpolatedWithTheHitsBarycentrics) {
  TriangleMesh m;
  m.positions = {{{0, 0, 0}}, {{1, 0, 0}}, {{0, 1, 0}}};
  m.normals = {normalize(Vec3{{-1, 0, 1}}), normalize(Vec3{{1, 0, 1}}), normalize(Vec3{{0, 1, 1}})};
  m.triangles = {{0, 1, 2}};
  const MeshShape shape(m);
  const Ray ray{{{0.2, 0.5, 2}}, {{0, 0, -1}}};
  const auto t = shape.intersect(ray, {});
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 2.0, 1e-6);
  // Barycentrics of (0.2, 0.5): u = 0.2 towards corner 1, v = 0.5 towards corner 2.
  const Vec3 expected = normalize(m.normals[0] * 0.3 + m.normals[1] * 0.2 + m.normals[2] * 0.5);
  const Vec3 n = shape.normal_at(ray, *t);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(n[i], expected[i], 1e-6);
  // normal(p), by the closest triangle, agrees on the surface.
  const Vec3 np = shape.normal(ray.at(*t));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(np[i], expected[i], 1e-6);
  // The hit's detail holds the triangle and barycentrics, and gives the same normal without a query.
  const auto hit = shape.intersect_hit(ray, {});
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->detail.primitive, 0u);
  EXPECT_NEAR(hit->detail.u, 0.2, 1e-6);
  EXPECT_NEAR(hit->detail.v, 0.5, 1e-6);
  const Vec3 nd = shape.normal_for(hit->detail, ray, *t);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(nd[i], expected[i], 1e-6);
  const auto seg = shape.intersect_segment_hit(ray.origin, ray.at(4.0), {0.0, 1.0});
  ASSERT_TRUE(seg);
  EXPECT_NEAR(seg->t, 0.5, 1e-6);
  EXPECT_EQ(seg->detail.primitive, 0u);
  EXPECT_NEAR(seg->detail.u, 0.2, 1e-6);
}

// A mesh wall (in z = 0) as the only object, behind one deflector that bends
// rays crossing it near the middle.
Scene deflected_wall(const TriangleMesh& wall) {
  Scene s;
  SceneObject o{std::make_unique<MeshShape>(wall), {}};
  s.objects.push_back(std::move(o));
  s.field = DeflectorField({Deflector{{{0.1, 0.2, 0.1}}, {{0.3, -0.2, 0.45}}, 1.2}});
  return s;
}

// The tracer's hits on a mesh, straight and curved, carry the triangle and
// barycentrics of the point they report: the normal read off them is the one
// interpolated here at hit.object_point.
TEST(MeshIntersect, TracerHitsCarryTheirTriangleForTheNormal) {
  TriangleMesh m;
  m.positions = {{{-3, -3, 0}}, {{3, -3, 0}}, {{3, 3, 0}}, {{-3, 3, 0}}};
  m.normals = {normalize(Vec3{{-1, -1, 2}}), normalize(Vec3{{1, -0.5, 2}}), normalize(Vec3{{0.7, 1, 2}}),
               normalize(Vec3{{-0.4, 0.8, 2}})};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  const Scene s = deflected_wall(m);
  const Tracer tracer(s);
  TraceScratch scratch;
  // Barycentric interpolation on whichever triangle holds p (z = 0), in double.
  const auto expected_normal = [&](const Vec3& p) {
    for (const auto& tri : m.triangles) {
      const Vec3 a = m.positions[tri[0]], e1 = m.positions[tri[1]] - a, e2 = m.positions[tri[2]] - a;
      const double det = e1[0] * e2[1] - e1[1] * e2[0];
      const double u = ((p[0] - a[0]) * e2[1] - (p[1] - a[1]) * e2[0]) / det;
      const double v = (e1[0] * (p[1] - a[1]) - e1[1] * (p[0] - a[0])) / det;
      if (u >= -1e-9 && v >= -1e-9 && u + v <= 1 + 1e-9)
        return normalize(m.normals[tri[0]] * (1 - u - v) + m.normals[tri[1]] * u + m.normals[tri[2]] * v);
    }
    return Vec3{};
  };
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  int curved = 0, straight = 0;
  for (int k = 0; k < 300; ++k) {
    const Ray ray{{{u(rng), u(rng), 4}}, normalize(Vec3{{0.2 * u(rng), 0.2 * u(rng), -1}})};
    const auto hit = tracer.first_hit(ray, {}, {2e-3, 0}, scratch);
    ASSERT_TRUE(hit.has_value());
    (hit->curved ? curved : straight) += 1;
    ASSERT_NE(hit->detail.primitive, HitDetail::kNone) << "ray " << k;
    const Vec3 n = s.objects[0].shape->normal_for(hit->detail, ray, hit->t);
    const Vec3 want = expected_normal(hit->object_point);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(n[i], want[i], 1e-5) << "ray " << k << (hit->curved ? " (curved)" : "");
  }
  EXPECT_GT(curved, 50);
  EXPECT_GT(straight, 50);
}

// Embree holds float vertices; measured from the world's origin, a unit quad
// at x = 1e7 (where floats are 1 apart) collapsed and was never hit. Measured
// from the mesh's centre, it is hit where it lies, however far out.
TEST(MeshIntersect, MeshesFarFromTheOriginKeepTheirShape) {
  for (const double x : {0.0, 1e7, 1e9, 1e12}) {
    SCOPED_TRACE(x);
    TriangleMesh quad;
    quad.positions = {{{x - 0.5, -0.5, 0}}, {{x + 0.5, -0.5, 0}}, {{x + 0.5, 0.5, 0}}, {{x - 0.5, 0.5, 0}}};
    quad.normals.assign(4, Vec3{{0, 0, 1}});
    quad.triangles = {{0, 1, 2}, {0, 2, 3}};
    const MeshShape shape(quad);
    int hits = 0, misses = 0;
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) {
        const double u = -0.55 + 1.1 * (i + 0.5) / 12, v = -0.55 + 1.1 * (j + 0.5) / 12;
        const auto t = shape.intersect({{{x + u, v, 5}}, {{0, 0, -1}}}, {0.0, 100.0});
        const bool inside = std::abs(u) < 0.5 && std::abs(v) < 0.5;
        EXPECT_EQ(t.has_value(), inside) << u << " " << v;
        if (t) {
          EXPECT_NEAR(*t, 5.0, 1e-5);
        }
        (inside ? hits : misses) += 1;
      }
    EXPECT_GT(hits, 80);
    EXPECT_GT(misses, 20);
    // The closest-triangle query measures from the centre too.
    EXPECT_NEAR(shape.signed_distance({{x + 0.1, 0.2, 0.3}}), 0.3, 1e-6);
  }
}

// Meshes too big for Embree's float triangle test (it multiplies three
// lengths: a quad 2e13 across overflowed, hit at t = infinity) are traced in a
// frame scaled down by a power of two, and hit where they are.
TEST(MeshIntersect, HugeMeshesAreHitWhereTheyAre) {
  for (const double size : {1e6, 2e13, 1e16, 1e18}) {
    SCOPED_TRACE(size);
    const double z = -0.1 * size;
    TriangleMesh quad;
    quad.positions = {{{-size, -size, z}}, {{size, -size, z}}, {{size, size, z}}, {{-size, size, z}}};
    quad.normals.assign(4, Vec3{{0, 0, 1}});
    quad.triangles = {{0, 1, 2}, {0, 2, 3}};
    const MeshShape shape(quad);
    for (const double x : {0.0, 0.3, -0.7}) {
      const Ray ray{{{x * size, 0.2 * size, 5}}, {{0, 0, -1}}};
      const auto hit = shape.intersect(ray, {0.0, std::numeric_limits<double>::infinity()});
      ASSERT_TRUE(hit.has_value()) << x;
      EXPECT_NEAR(*hit, 5 - z, 1e-6 * (5 - z)) << x;
      EXPECT_TRUE(shape.occludes(ray, {0.0, std::numeric_limits<double>::infinity()}));
      EXPECT_FALSE(shape.intersect({{{1.5 * size, 0, 5}}, {{0, 0, -1}}}, {0.0, std::numeric_limits<double>::infinity()}));
    }
    EXPECT_NEAR(shape.signed_distance({{0.1 * size, 0.2 * size, z + 0.3 * size}}), 0.3 * size, 1e-6 * size);
  }
}

TEST(MeshIntersect, InsideAndSignedDistanceOfAClosedMesh) {
  const MeshShape sphere(icosphere({{0, 0, 0}}, 1.0, 3));
  EXPECT_TRUE(sphere.inside({{0.1, 0.2, -0.3}}));
  EXPECT_FALSE(sphere.inside({{1.1, 0.2, -0.3}}));
  EXPECT_NEAR(sphere.signed_distance({{0, 0, 0.5}}), -0.5, 0.01);
  EXPECT_NEAR(sphere.signed_distance({{0, 2, 0}}), 1.0, 0.01);
  EXPECT_FALSE(sphere.has_signed_distance());
}

TEST(MeshIntersect, ConcurrentQueriesAgreeWithSerialOnes) {
  const MeshShape shape(test_mesh());
  std::vector<Ray> rays;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 20000; ++k) {
    const Vec3 o{{3 * u(rng), 3 * u(rng), 3}};
    rays.push_back({o, normalize(Vec3{{u(rng), u(rng), 0}} - o)});
  }
  std::vector<double> serial(rays.size()), parallel(rays.size());
  for (std::size_t k = 0; k < rays.size(); ++k) serial[k] = shape.intersect(rays[k], {}).value_or(-1);
  tbb::parallel_for(std::size_t{0}, rays.size(),
                    [&](std::size_t k) { parallel[k] = shape.intersect(rays[k], {}).value_or(-1); });
  EXPECT_EQ(serial, parallel);
}

// A mesh wall (x in [-2, 0.2], z = 0) and an analytic sphere at (0.5, 0, z) in
// one scene: whichever is nearer along the ray wins.
Scene wall_and_sphere(double sphere_z) {
  Scene s;
  TriangleMesh wall;
  wall.positions = {{{-2, -2, 0}}, {{0.2, -2, 0}}, {{0.2, 2, 0}}, {{-2, 2, 0}}};
  wall.normals.assign(4, Vec3{{0, 0, 1}});
  wall.triangles = {{0, 1, 2}, {0, 2, 3}};
  SceneObject mesh{std::make_unique<MeshShape>(wall), {}};
  SceneObject ball{std::make_unique<Sphere>(Vec3{{0.5, 0, sphere_z}}, 0.5), {}};
  s.objects.push_back(std::move(mesh));
  s.objects.push_back(std::move(ball));
  return s;
}

TEST(MeshIntersect, MeshAndSphereOccludeEachOtherStraight) {
  const Ray ray{{{0.1, 0, 5}}, {{0, 0, -1}}};
  TraceScratch scratch;
  const Tolerance tol{1e-4, 0};
  {
    const Scene s = wall_and_sphere(1.0);  // sphere in front of the wall
    const auto hit = Tracer(s).first_hit(ray, {}, tol, scratch);
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->object, 1u);
    EXPECT_NEAR(hit->t, 5 - 1 - std::sqrt(0.25 - 0.16), 1e-9);  // 0.4 off the centre: half-chord 0.3
  }
  {
    const Scene s = wall_and_sphere(-1.0);  // sphere behind it
    const auto hit = Tracer(s).first_hit(ray, {}, tol, scratch);
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->object, 0u);
    EXPECT_NEAR(hit->t, 5.0, 1e-6);
    // Shadow rays: blocked by the wall at t = 5, the sphere behind it, or
    // nothing on a range that stops short of both.
    const Tracer tracer(s);
    EXPECT_TRUE(tracer.occluded(ray, {0.0, 5.1}, tol, scratch));
    EXPECT_FALSE(tracer.occluded(ray, {0.0, 4.9}, tol, scratch));
    EXPECT_TRUE(tracer.occluded({{{0.6, 0, 5}}, {{0, 0, -1}}}, {0.0, 10.0}, tol, scratch));  // past the wall's edge: the sphere
    EXPECT_FALSE(tracer.occluded({{{0.6, 0, 5}}, {{0, 0, -1}}}, {0.0, 5.2}, tol, scratch));
  }
}

TEST(MeshIntersect, MeshAndSphereOccludeEachOtherThroughDeflectors) {
  // One large field holds the sphere and the wall's edge, so the curved part
  // of each ray meets both; an independent march along T(L(t)) says which one
  // the ray should see first.
  for (const double z : {0.8, -0.8}) {
    SCOPED_TRACE(z);
    Scene s = wall_and_sphere(z);
    s.field = DeflectorField({Deflector{{{0.3, 0, 0}}, {{-0.5, 0, 0.2}}, 1.6}});
    TraceScratch scratch;
    const Tracer tracer(s);
    int seen[2] = {0, 0}, mismatches = 0;
    for (int k = 0; k < 80; ++k) {
      const Ray ray{{{-1.0 + 0.03 * k, 0.1, 5}}, {{0, 0, -1}}};
      const auto hit = tracer.first_hit(ray, {}, {1e-6, 0}, scratch);
      int expected = -1;  // none
      Vec3 previous = s.field.transform(ray.at(0));
      for (double t = 1e-4; t < 12 && expected < 0; t += 1e-4) {
        const Vec3 q = s.field.transform(ray.at(t));
        if (length(q - Vec3{{0.5, 0, z}}) <= 0.5) expected = 1;
        if (expected < 0 && previous[2] > 0 && q[2] <= 0) {
          const double f = previous[2] / (previous[2] - q[2]);
          const Vec3 c = previous + (q - previous) * f;
          if (c[0] >= -2 && c[0] <= 0.2 && std::abs(c[1]) <= 2) expected = 0;
        }
        previous = q;
      }
      const int got = hit ? static_cast<int>(hit->object) : -1;
      // Shadow rays ask only whether something is there: the same chords, unrefined.
      EXPECT_EQ(tracer.occluded(ray, {}, {1e-6, 0}, scratch), hit.has_value());
      mismatches += got != expected;
      if (got >= 0) ++seen[got];
    }
    EXPECT_LE(mismatches, 2);  // a grazing ray may fall either way of an edge at the march's step
    EXPECT_GT(seen[0], 5);
    EXPECT_GT(seen[1], 5);
  }
}

// Curved hits on an open mesh are refined onto the true curve: against the
// root of the surface's height along T(L(t)) found by bisection here. Where the
// curve crosses the plane of the triangle its chord hit within that triangle,
// the root of that plane: to rounding. On a roof whose ridge the rays cross
// with long chords (tolerance 2e-2), some chords hit one panel where the curve
// meets the other; those are refined by ever shorter chords, to about 1e-6 of
// the parameter (refine_by_chords stops once a round's move predicts that).
TEST(MeshIntersect, CurvedHitsOnAMeshAreRefinedOntoTheCurve) {
  TriangleMesh wall;
  wall.positions = {{{-3, -3, 0}}, {{3, -3, 0}}, {{3, 3, 0}}, {{-3, 3, 0}}};
  wall.normals.assign(4, Vec3{{0, 0, 1}});
  wall.triangles = {{0, 1, 2}, {0, 2, 3}};
  // A roof along y: z = 0.3 - |x|, ridge at x = 0.
  TriangleMesh roof;
  roof.positions = {{{-3, -3, -2.7}}, {{0, -3, 0.3}}, {{0, 3, 0.3}}, {{-3, 3, -2.7}}, {{3, -3, -2.7}}, {{3, 3, -2.7}}};
  roof.normals.assign(6, Vec3{{0, 0, 1}});
  roof.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}};
  const auto check = [](const TriangleMesh& mesh, auto height, double spread, double tolerance, double accuracy) {
    const Scene s = deflected_wall(mesh);
    const Tracer tracer(s);
    TraceScratch scratch;
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> u(-spread, spread);
    int curved = 0;
    for (int k = 0; k < 200; ++k) {
      const Ray ray{{{u(rng), u(rng), 4}}, normalize(Vec3{{0.2 * u(rng), 0.2 * u(rng), -1}})};
      const auto hit = tracer.first_hit(ray, {}, {tolerance, 0}, scratch);
      EXPECT_TRUE(hit.has_value());
      if (!hit || !hit->curved) continue;
      ++curved;
      const auto above = [&](double t) { const Vec3 q = s.field.transform(ray.at(t)); return q[2] - height(q); };
      double lo = hit->t - 0.2, hi = hit->t + 0.2;  // the chord's hit is within the tolerance of the curve
      EXPECT_GT(above(lo), 0);
      EXPECT_LT(above(hi), 0);
      for (int it = 0; it < 100; ++it) (above(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
      EXPECT_NEAR(hit->t, lo, accuracy * (1 + lo)) << "ray " << k;
    }
    EXPECT_GT(curved, 100);
  };
  check(wall, [](const Vec3&) { return 0.0; }, 0.8, 2e-3, 1e-11);
  check(roof, [](const Vec3& q) { return 0.3 - std::abs(q[0]); }, 0.3, 5e-2, 2e-6);
}

// Where a curve grazes a mesh, the chord that meets it can run within the
// tolerance of the surface for a long stretch, and cross it far from where the
// curve first does: the curve dipped in earlier and the hit was where it left,
// so its shading point lay inside and its shadow rays were all blocked (black
// pixels on a deflected sphere's silhouette). The hit must be the curve's first
// crossing: no point of the curve before it lies inside the (convex) mesh by
// more than a sliver, by a test against every face plane written here.
TEST(MeshIntersect, CurvedHitsWhereTheCurveGrazesAMeshAreItsFirstCrossing) {
  const TriangleMesh sphere = icosphere({}, 1.0, 3);
  std::vector<std::pair<Vec3, Vec3>> planes;  // (point, outward normal) of each face
  for (const auto& tri : sphere.triangles) {
    const Vec3 &a = sphere.positions[tri[0]], &b = sphere.positions[tri[1]], &c = sphere.positions[tri[2]];
    Vec3 n = normalize(cross(b - a, c - a));
    if (dot(n, a) < 0) n = -n;
    planes.emplace_back(a, n);
  }
  const auto depth_inside = [&](const Vec3& p) {  // > 0 inside, by how far
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& [a, n] : planes) nearest = std::min(nearest, -dot(n, p - a));
    return nearest;
  };
  Scene s;
  s.camera.position = {{0.5, 0.8, 4.5}};
  s.camera.fov = 40;
  s.film = {128, 128, 1};
  s.objects.push_back({std::make_unique<MeshShape>(TriangleMesh(sphere)), {}});
  s.field = DeflectorField({Deflector{{{1.1, 0.3, 0.2}}, {{-0.45, 0, 0}}, 0.75}});
  const Tracer tracer(s);
  TraceScratch scratch;
  const Tolerance tolerance{0.02, 0};
  int grazing = 0, deep = 0;
  for (int j = 0; j < s.film.height; ++j)
    for (int i = 0; i < s.film.width; ++i) {
      const Ray ray = s.camera.generate(i + 0.5, j + 0.5, s.film.width, s.film.height);
      const auto hit = tracer.first_hit(ray, {}, tolerance, scratch);
      if (!hit || !hit->curved) continue;
      // Only hits near the silhouette: the curve runs along the surface there.
      const Vec3 n = normalize(hit->object_point);
      if (std::abs(dot(n, hit->object_direction)) > 0.3) continue;
      ++grazing;
      double deepest = 0;
      for (double t = hit->t - 0.4; t < hit->t - 1e-6; t += 2e-4)
        deepest = std::max(deepest, depth_inside(s.field.transform(ray.at(t))));
      if (deepest > tolerance.absolute / 16) {
        ++deep;
        ADD_FAILURE() << "pixel (" << i << ", " << j << "): the curve is " << deepest << " inside the mesh before its hit";
      }
    }
  EXPECT_GT(grazing, 20);
  EXPECT_EQ(deep, 0);
}

// A coarse mesh sphere lit like the sphere it tessellates: at its silhouette the
// interpolated normal can face away from the viewer while the triangle faces
// it; turning that normal round lit the surface from inside and started its
// shadow rays there, so rim pixels showed only the ambient light. Straight and
// through a deflector, no pixel both cover may be dark on the mesh where the
// sphere is lit.
TEST(MeshIntersect, CoarseMeshSilhouettesAreLitAsTheSphereTheyTessellate) {
  const auto scene_with = [](ShapePtr shape, bool deflected) {
    Scene s;
    s.camera.position = {{0.5, 0.8, 4.5}};
    s.camera.fov = 40;
    s.film = {160, 160, 1};
    s.objects.push_back({std::move(shape), {}});
    s.lights.push_back({Light::Type::Directional, {}, {{-0.3, -0.5, -1}}, {{1, 1, 1}}});
    if (deflected) s.field = DeflectorField({Deflector{{{1.1, 0.3, 0.2}}, {{-0.45, 0, 0}}, 0.75}});
    return s;
  };
  for (const int levels : {2, 3}) {
    for (const bool deflected : {false, true}) {
      SCOPED_TRACE(::testing::Message() << levels << " levels, deflected " << deflected);
      const Image mesh = render(scene_with(std::make_unique<MeshShape>(icosphere({}, 1.0, levels)), deflected), {});
      const Image sphere = render(scene_with(std::make_unique<Sphere>(Vec3{}, 1.0), deflected), {});
      const double ambient = Material{}.ambient * Material{}.color[0];
      int dark = 0, covered = 0;
      for (std::size_t p = 0; p < mesh.pixel_count(); ++p) {
        if (mesh.rgba[4 * p + 3] < 1 || sphere.rgba[4 * p + 3] < 1) continue;
        ++covered;
        dark += mesh.rgba[4 * p] < ambient + 0.01 && sphere.rgba[4 * p] > ambient + 0.1;
      }
      EXPECT_GT(covered, 5000);
      EXPECT_EQ(dark, 0);
    }
  }
}

// A mesh box and the analytic box it tessellates, rendered through the same
// deflector, cover the same pixels: curved hits on meshes land where they should.
TEST(MeshIntersect, DeflectedMeshBoxCoversWhatTheAnalyticBoxCovers) {
  const auto scene_with = [](ShapePtr shape) {
    Scene s;
    s.camera.position = {{1.2, 0.6, 6}};
    s.camera.look_at = {{1.0, 0, 0}};
    s.camera.fov = 30;
    s.film = {96, 72, 1};
    SceneObject o{std::move(shape), {}};
    s.objects.push_back(std::move(o));
    s.field = DeflectorField({Deflector{{{1.3, 0.1, 0.1}}, {{-0.5, 0, 0}}, 0.8}});
    return s;
  };
  const Scene mesh = scene_with(std::make_unique<MeshShape>(box_mesh({{-1, -1, -1}}, {{1, 1, 1}}, 3)));
  const Scene box = scene_with(std::make_unique<Box>(Vec3{{-1, -1, -1}}, Vec3{{1, 1, 1}}));
  const Image a = render(mesh, {}), b = render(box, {});
  int differ = 0, covered = 0;
  double shading = 0;
  for (std::size_t p = 0; p < a.pixel_count(); ++p) {
    const bool ca = a.rgba[4 * p + 3] > 0.5f, cb = b.rgba[4 * p + 3] > 0.5f;
    differ += ca != cb;
    if (ca && cb) {
      ++covered;
      for (int c = 0; c < 3; ++c) shading += std::abs(a.rgba[4 * p + c] - b.rgba[4 * p + c]);
    }
  }
  EXPECT_LE(differ, 3);
  EXPECT_GT(covered, 1000);
  EXPECT_LT(shading / (3 * covered), 0.01);  // flat normals through the same J^T
}

}  // namespace
}  // namespace deflect
