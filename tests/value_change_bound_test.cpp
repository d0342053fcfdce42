// The iso mode's bound on how fast a volume's value can change: for points p
// and q within reach of each other, |V(p) - V(q)| <= bound(brick of p) |p - q|,
// checked against random pairs on a rotated, anisotropic grid of random
// values; and local: a spike raises the bound near it, not across the grid.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "volume/brick_map.h"
#include "volume/value_change_bound.h"
#include "volume/volume_grid.h"

namespace deflect {
namespace {

// Voxels 0.7 x 1.3 x 2 apart, turned 30 degrees about z.
Affine3 turned_anisotropic() {
  Affine3 a;
  const double c = std::cos(0.5236), s = std::sin(0.5236), size[3] = {0.7, 1.3, 2.0};
  const double r[3][3] = {{c, -s, 0}, {s, c, 0}, {0, 0, 1}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a.linear(i, j) = r[i][j] * size[j];
  a.offset = {{-3, 2, 1}};
  return a;
}

TEST(ValueChangeBound, HoldsForRandomPairsWithinReach) {
  const GridSize n{40, 30, 20};
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> value(0.0f, 1.0f);
  std::vector<float> values(static_cast<std::size_t>(n[0] * n[1] * n[2]));
  for (float& v : values) v = value(rng);
  values[5 + 40 * (7 + 30 * 9)] = 50.0f;  // one steep voxel
  const VolumeGrid grid(n, values, turned_anisotropic());
  const BrickMap bricks(grid);
  const ValueChangeBound bound(grid, bricks);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vec3 extent = grid.index_extent();
  int tight = 0;
  for (int k = 0; k < 200000; ++k) {
    Vec3 p, q;
    for (int a = 0; a < 3; ++a) p[a] = unit(rng) * extent[a];
    // q within up to 1.5 world units (about 2 voxels) of p, clamped into the grid as samples are.
    Vec3 step{{unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5}};
    const Vec3 world_q = grid.index_to_world().apply(p) + normalize(step) * (1.5 * unit(rng));
    q = grid.world_to_index().apply(world_q);
    for (int a = 0; a < 3; ++a) q[a] = std::clamp(q[a], 0.0, extent[a]);
    const double distance = length(grid.index_to_world().apply(q) - grid.index_to_world().apply(p));
    if (!(distance > 0)) continue;
    const double change = std::abs(grid.sample(p) - grid.sample(q));
    const double allowed =
        bound.per_world(bricks.brick_of(static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])),
                        distance) *
        distance;
    ASSERT_LE(change, allowed * (1 + 1e-5) + 1e-6) << "p " << p[0] << " " << p[1] << " " << p[2];
    tight += change > 0.25 * allowed;
  }
  EXPECT_GT(tight, 100) << "the bound is never approached: the check proves little";
}

TEST(ValueChangeBound, ASpikeRaisesTheBoundNearItOnly) {
  const GridSize n{64, 16, 16};
  std::vector<float> values(static_cast<std::size_t>(n[0] * n[1] * n[2]));
  for (std::int64_t k = 0; k < n[2]; ++k)
    for (std::int64_t j = 0; j < n[1]; ++j)
      for (std::int64_t i = 0; i < n[0]; ++i) values[static_cast<std::size_t>(i + n[0] * (j + n[1] * k))] = 0.01f * i;
  values[static_cast<std::size_t>(60 + n[0] * (8 + n[1] * 8))] = 100.0f;
  const VolumeGrid grid(n, values, Affine3{});
  const BrickMap bricks(grid);
  const ValueChangeBound bound(grid, bricks);
  const double near_spike = bound.per_world(bricks.brick_of(60, 8, 8), 1.0);
  const double far_away = bound.per_world(bricks.brick_of(4, 8, 8), 1.0);
  EXPECT_GT(near_spike, 99.0);
  EXPECT_NEAR(far_away, 0.01, 1e-4);  // the ramp's slope, one value in 100 per voxel
  EXPECT_GT(bound.per_world(bricks.brick_of(4, 8, 8), 100.0), 99.0) << "past a brick's reach, the grid's bound";
}

}  // namespace
}  // namespace deflect
