// The shading volume a shaded dvr sample reads: since the opacity test takes
// its value from here instead of from the grid, lane 0 must be bit for bit the
// grid's trilinear value; lanes 1-3 must be the trilinear interpolation of the
// voxels' world-space central differences (one-sided at the border), written
// out separately here, on a grid with an anisotropic, sheared index-to-world map.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "volume/shading_volume.h"

namespace deflect {
namespace {

constexpr std::int64_t kX = 13, kY = 9, kZ = 11;

VolumeGrid test_grid() {
  std::vector<float> v(static_cast<std::size_t>(kX * kY * kZ));
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> noise(0.0f, 40.0f);
  for (std::int64_t k = 0; k < kZ; ++k)
    for (std::int64_t j = 0; j < kY; ++j)
      for (std::int64_t i = 0; i < kX; ++i)
        v[static_cast<std::size_t>(i + kX * (j + kY * k))] =
            static_cast<float>(3.0 * i - 2.0 * j * j + 0.5 * i * k) + noise(rng);
  Affine3 a;
  a.linear(0, 0) = 0.8, a.linear(1, 1) = 1.3, a.linear(2, 2) = 2.0, a.linear(0, 1) = 0.25;
  a.offset = {{-4, 1, 7}};
  return VolumeGrid({kX, kY, kZ}, std::move(v), a);
}

// World-space gradient at voxel (i, j, k) by central differences, from the definition.
Vec3 voxel_gradient(const VolumeGrid& g, std::int64_t i, std::int64_t j, std::int64_t k) {
  const std::int64_t n[3] = {kX, kY, kZ}, at[3] = {i, j, k};
  Vec3 gi;
  for (int a = 0; a < 3; ++a) {
    std::int64_t lo[3] = {i, j, k}, hi[3] = {i, j, k};
    lo[a] = at[a] > 0 ? at[a] - 1 : 0;
    hi[a] = at[a] < n[a] - 1 ? at[a] + 1 : n[a] - 1;
    gi[a] = (g.at(hi[0], hi[1], hi[2]) - g.at(lo[0], lo[1], lo[2])) / static_cast<double>(hi[a] - lo[a]);
  }
  // d/dx_world = A^-T d/dx_index for x_world = A x_index + o.
  return g.world_to_index().linear.transposed() * gi;
}

TEST(ShadingVolume, ValueIsTheGridsAndGradientIsInterpolatedCentralDifferences) {
  const VolumeGrid grid = test_grid();
  const ShadingVolume shading(grid);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> ux(0.0f, kX - 1.0f), uy(0.0f, kY - 1.0f), uz(0.0f, kZ - 1.0f);
  for (int s = 0; s < 2000; ++s) {
    // Some points on the far faces and corners, where the last cell is used.
    float x = ux(rng), y = uy(rng), z = uz(rng);
    if (s % 7 == 0) x = kX - 1.0f;
    if (s % 11 == 0) y = kY - 1.0f;
    if (s % 13 == 0) z = 0.0f;
    const ShadingVolume::Float4 v = shading.sample(x, y, z);
    ASSERT_EQ(v[0], grid.sample(x, y, z)) << x << " " << y << " " << z;
    // Brute-force trilinear weights over the 8 corners of the cell.
    const auto i = std::min<std::int64_t>(static_cast<std::int64_t>(x), kX - 2);
    const auto j = std::min<std::int64_t>(static_cast<std::int64_t>(y), kY - 2);
    const auto k = std::min<std::int64_t>(static_cast<std::int64_t>(z), kZ - 2);
    const double fx = x - i, fy = y - j, fz = z - k;
    Vec3 expected{};
    for (int c = 0; c < 8; ++c) {
      const int di = c & 1, dj = (c >> 1) & 1, dk = c >> 2;
      const double w = (di ? fx : 1 - fx) * (dj ? fy : 1 - fy) * (dk ? fz : 1 - fz);
      expected += voxel_gradient(grid, i + di, j + dj, k + dk) * w;
    }
    // Float storage and float lerps against double: a few float steps of the gradient's scale.
    for (int a = 0; a < 3; ++a) ASSERT_NEAR(v[a + 1], expected[a], 1e-4 * (1.0 + std::abs(expected[a]))) << a;
  }
}

}  // namespace
}  // namespace deflect
