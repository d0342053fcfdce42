// The occupancy grid and the hit targets built on it, against answers
// computed here by brute force: every box overlap the grid is asked about,
// dense points on every triangle of a mesh, every triangle's box against the
// balls the grid calls clear, and the true curve along chords the flattener
// calls clear, sampled densely against every triangle.
#include <gtest/gtest.h>

#include <random>

#include "core/curved_ray.h"
#include "core/occupancy_grid.h"
#include "mesh/mesh_primitives.h"
#include "mesh/mesh_shape.h"
#include "render/scene_targets.h"

namespace deflect {
namespace {

bool overlap(const Vec3& alo, const Vec3& ahi, const Vec3& blo, const Vec3& bhi) {
  for (int a = 0; a < 3; ++a)
    if (alo[a] > bhi[a] || ahi[a] < blo[a]) return false;
  return true;
}

Vec3 random_in(std::mt19937_64& rng, const Vec3& lo, const Vec3& hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return {{lo[0] + u(rng) * (hi[0] - lo[0]), lo[1] + u(rng) * (hi[1] - lo[1]), lo[2] + u(rng) * (hi[2] - lo[2])}};
}

TEST(OccupancyGrid, NeverCallsClearABoxThatTouchesAMarkedOne) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> size(0.0, 0.3), qsize(0.0, 0.6);
  const Vec3 lo{{-1, -0.5, -2}}, hi{{1.5, 0.5, 2}};
  for (const int cells : {1, 5, 40}) {
    OccupancyGrid grid(lo, hi, (hi[0] - lo[0]) / cells, 64);
    std::vector<std::pair<Vec3, Vec3>> marked;
    for (int k = 0; k < 30; ++k) {
      // Some boxes stick out of the region or lie wholly outside it.
      const Vec3 c = random_in(rng, lo - splat<3>(0.5), hi + splat<3>(0.5)), e = splat<3>(size(rng));
      marked.push_back({c - e, c + e});
      grid.mark(c - e, c + e);
    }
    grid.seal();
    int clear = 0, touching = 0;
    for (int q = 0; q < 20000; ++q) {
      const Vec3 c = random_in(rng, lo, hi), e{{qsize(rng), qsize(rng), qsize(rng)}};
      const Vec3 qlo = max(c - e, lo), qhi = min(c + e, hi);
      ASSERT_TRUE(grid.contains(qlo, qhi));
      bool truth = false;
      for (const auto& [mlo, mhi] : marked) truth = truth || overlap(qlo, qhi, mlo, mhi);
      const bool said = grid.any_marked(qlo, qhi);
      if (truth) {
        EXPECT_TRUE(said) << "cells " << cells << " query " << q;
      }
      clear += !said;
      touching += truth;
    }
    if (cells == 40) {
      EXPECT_GT(clear, 1000);  // the answers are not all "touching"
    }
    EXPECT_GT(touching, 1000);
  }
}

TEST(OccupancyGrid, RegionAndNaN) {
  OccupancyGrid grid({{0, 0, 0}}, {{1, 1, 1}}, 0.1, 16);
  grid.mark({{0.5, 0.5, 0.5}}, {{0.55, 0.55, 0.55}});
  grid.seal();
  EXPECT_EQ(grid.marked_cells(), 1u);
  EXPECT_FALSE(grid.contains({{-0.1, 0, 0}}, {{0.2, 0.2, 0.2}}));
  EXPECT_FALSE(grid.contains({{0, 0, 0}}, {{0.2, 1.1, 0.2}}));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(grid.contains({{nan, 0, 0}}, {{0.2, 0.2, 0.2}}));
  EXPECT_TRUE(grid.contains({{0, 0, 0}}, {{1, 1, 1}}));
  EXPECT_TRUE(grid.any_marked({{0, 0, 0}}, {{1, 1, 1}}));
  EXPECT_FALSE(grid.any_marked({{0, 0, 0}}, {{0.45, 1, 1}}));
  // A default grid holds no region: every query falls back to the objects' boxes.
  EXPECT_FALSE(OccupancyGrid().contains({{0, 0, 0}}, {{0, 0, 0}}));
}

// A mesh that fills little of its box, seen through a field over part of it.
Scene mesh_scene() {
  Scene s;
  TriangleMesh mesh = icosphere({{0, 0, 0}}, 0.6, 3);
  const TriangleMesh other = icosphere({{1.6, 0.4, -0.3}}, 0.35, 2);
  const auto base = static_cast<std::uint32_t>(mesh.positions.size());
  mesh.positions.insert(mesh.positions.end(), other.positions.begin(), other.positions.end());
  mesh.normals.insert(mesh.normals.end(), other.normals.begin(), other.normals.end());
  for (auto t : other.triangles) mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  SceneObject o{std::make_unique<MeshShape>(std::move(mesh)), {}, {}};
  o.bounds = o.shape->bounds();
  s.objects.push_back(std::move(o));
  s.field = DeflectorField({Deflector{{{0.8, 0.1, 0}}, {{0, 0.4, 0.1}}, 1.1},
                            Deflector{{{1.4, 0.3, -0.2}}, {{-0.2, 0, 0.25}}, 0.7}});
  return s;
}

const TriangleMesh& scene_mesh(const Scene& s) { return dynamic_cast<const MeshShape&>(*s.objects[0].shape).mesh(); }

TEST(SceneTargets, DensePointsOnEveryTriangleAreOccupied) {
  const Scene s = mesh_scene();
  const HitTargets targets = scene_hit_targets(s);
  ASSERT_GT(targets.grid.marked_cells(), 0u);
  const TriangleMesh& mesh = scene_mesh(s);
  int inside_region = 0;
  for (const auto& tri : mesh.triangles) {
    const Vec3 &a = mesh.positions[tri[0]], &b = mesh.positions[tri[1]], &c = mesh.positions[tri[2]];
    for (int i = 0; i <= 12; ++i)
      for (int j = 0; i + j <= 12; ++j) {
        const Vec3 p = a + (b - a) * (i / 12.0) + (c - a) * (j / 12.0);
        inside_region += targets.grid.contains(p, p);
        ASSERT_TRUE(targets.may_touch_box(p, p));
        ASSERT_TRUE(targets.may_touch_ball(p, 0.0));
      }
  }
  EXPECT_GT(inside_region, 10000);  // most of it lies where the grid speaks
}

TEST(SceneTargets, BallsCalledClearMissEveryTrianglesBox) {
  const Scene s = mesh_scene();
  const HitTargets targets = scene_hit_targets(s);
  const TriangleMesh& mesh = scene_mesh(s);
  std::vector<TargetBox> boxes;
  for (const auto& tri : mesh.triangles) {
    TargetBox b{mesh.positions[tri[0]], mesh.positions[tri[0]]};
    for (int k = 1; k < 3; ++k) b.lo = min(b.lo, mesh.positions[tri[k]]), b.hi = max(b.hi, mesh.positions[tri[k]]);
    boxes.push_back(b);
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> radius(0.0, 0.25);
  int clear = 0, in_grid = 0;
  for (int q = 0; q < 4000; ++q) {
    // Mostly where the grid answers; some balls reach out of it, to the objects' boxes.
    const Vec3 c = random_in(rng, targets.grid.lo() - splat<3>(0.2), targets.grid.hi() + splat<3>(0.2));
    const double r = radius(rng);
    in_grid += targets.grid.contains(c - splat<3>(r), c + splat<3>(r));
    if (targets.may_touch_ball(c, r)) continue;
    ++clear;
    for (const TargetBox& b : boxes) ASSERT_FALSE(ball_meets_box(c, r, b)) << "query " << q;
  }
  EXPECT_GT(clear, 400);
  EXPECT_GT(in_grid, 1000);
}

// Chords the flattener calls clear (by the grid) keep the true curve, sampled
// densely, outside every triangle's box; the others are within the tolerance.
TEST(SceneTargets, ClearChordsKeepTheSampledCurveAwayFromTheMesh) {
  const Scene s = mesh_scene();
  const HitTargets targets = scene_hit_targets(s);
  const TriangleMesh& mesh = scene_mesh(s);
  const auto near_mesh = [&](const Vec3& p) {
    for (const auto& tri : mesh.triangles) {
      Vec3 lo = mesh.positions[tri[0]], hi = lo;
      for (int k = 1; k < 3; ++k) lo = min(lo, mesh.positions[tri[k]]), hi = max(hi, mesh.positions[tri[k]]);
      if (overlap(p, p, lo, hi)) return true;
    }
    return false;
  };
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double eps = 2e-3;
  int clear = 0, tight = 0;
  for (int k = 0; k < 60; ++k) {
    const Vec3 origin{{0.8 + 3 * u(rng), 0.2 + 3 * u(rng), 5}};
    const Vec3 aim{{0.8 + 0.9 * u(rng), 0.2 + 0.7 * u(rng), 0.5 * u(rng)}};
    const Ray ray{origin, normalize(aim - origin)};
    CurvedRayScratch scratch;
    const CurvedRay curved(s.field, ray, {0.0, 12.0}, scratch);
    for (const RayPart& part : curved.parts()) {
      if (!part.curved) continue;
      PartFlattener flat(curved, part, {eps, 0.0}, 1u << 20, &targets);
      for (PolylineVertex a = flat.vertex(); flat.next(); a = flat.vertex()) {
        const PolylineVertex b = flat.vertex();
        if (!flat.clear()) {
          ++tight;
          continue;
        }
        ++clear;
        for (int i = 0; i <= 200; ++i)
          ASSERT_FALSE(near_mesh(s.field.transform(ray.at(a.t + (b.t - a.t) * i / 200.0)))) << "ray " << k;
      }
    }
  }
  EXPECT_GT(clear, 60);
  EXPECT_GT(tight, 60);
}

}  // namespace
}  // namespace deflect
