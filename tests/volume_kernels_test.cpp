// The dvr inner loop's building blocks against plain references: the
// four-wide lighting and highlight table against their scalar forms (bit for
// bit, which keeps frames identical), the cell mask's per-axis tables against
// the corner ranges on a grid whose three sides differ, and the march's
// clamp and ceiling against the standard library.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "volume/cell_mask.h"
#include "volume/specular_table.h"
#include "volume/volume_lighting.h"
#include "volume/transfer_table.h"
#include "volume/volume_march.h"

namespace deflect {
namespace {

std::uint32_t bits(float f) { return std::bit_cast<std::uint32_t>(f); }

TEST(SpecularTable, FourWideMatchesScalarBitForBit) {
  const SpecularTable table(24.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> c(-0.5f, 1.5f);
  for (int n = 0; n < 20000; ++n) {
    Float4 v{c(rng), c(rng), c(rng), c(rng)};
    if (n == 0) v = Float4{0.0f, 1.0f, -0.0f, 0.99999994f};
    const Float4 four = table(v);
    for (int l = 0; l < 4; ++l) ASSERT_EQ(bits(four[l]), bits(table(v[l]))) << v[l];
  }
}

// Normals of every kind the shading volume holds: unit-ish, tiny, large, zero.
Float4 random_component(std::mt19937& rng, int n) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const float scale = n % 3 == 0 ? 1e-6f : n % 3 == 1 ? 1.0f : 300.0f;
  Float4 v{u(rng) * scale, u(rng) * scale, u(rng) * scale, u(rng) * scale};
  if (n % 7 == 0) v[n % 4] = 0.0f;
  return v;
}

TEST(VolumeLighting, FourWideMatchesScalarBitForBit) {
  std::vector<Light> lights(3);
  for (Light& l : lights) l.type = Light::Type::Directional;
  lights[0].direction = {{-0.6, -1, -0.5}}, lights[0].intensity = {{0.8, 0.8, 0.8}};
  lights[1].direction = {{1, -0.3, 0.2}}, lights[1].intensity = {{0.25, 0.25, 0.3}};
  lights[2].direction = {{0, 0, 1}}, lights[2].intensity = {{0.1, 0.5, 0.2}};
  for (const double specular : {0.0, 0.2}) {
    VolumeShading shading;
    shading.specular = specular;
    const SpecularTable table(shading.shininess);
    const VolumeLighting lighting(lights, shading, table, normalize(Vec3{{0.3, -0.8, 0.1}}));
    ASSERT_TRUE(lighting.four_wide());
    const Ray ray{{{0, 0, 0}}, {{0, 0, 1}}};
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> albedo(0.0f, 1.0f);
    for (int n = 0; n < 5000; ++n) {
      Float4 nx = random_component(rng, n), ny = random_component(rng, n + 1), nz = random_component(rng, n + 2);
      Float4 r{}, g{}, b{};
      for (int l = 0; l < 4; ++l) r[l] = albedo(rng), g[l] = albedo(rng), b[l] = albedo(rng);
      if (n == 0) nx[1] = ny[1] = nz[1] = 0.0f;  // no gradient: lit head-on
      Float4 r4 = r, g4 = g, b4 = b;
      lighting.shade_two_sided4(r4, g4, b4, nx, ny, nz);
      for (int l = 0; l < 4; ++l) {
        float r1 = r[l], g1 = g[l], b1 = b[l];
        lighting.shade(r1, g1, b1, nx[l], ny[l], nz[l], ray, 0.0, true);
        ASSERT_EQ(bits(r4[l]), bits(r1)) << n << " lane " << l;
        ASSERT_EQ(bits(g4[l]), bits(g1)) << n << " lane " << l;
        ASSERT_EQ(bits(b4[l]), bits(b1)) << n << " lane " << l;
      }
    }
  }
}

TEST(VolumeLighting, PointLightsAreNotFourWide) {
  std::vector<Light> lights(1);
  const VolumeShading shading;
  const SpecularTable table;
  EXPECT_FALSE(VolumeLighting(lights, shading, table, Vec3{{0, 0, 1}}).four_wide());
}

TEST(CellMask, MatchesCornerRangesOnAGridOfThreeDifferentSides) {
  // Integer values and opacity edges at half-integers: a cell's value range
  // lies either clearly inside or clearly outside the opaque band.
  const GridSize size{19, 11, 26};
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> value(0, 100);
  std::vector<float> v(static_cast<std::size_t>(size[0] * size[1] * size[2]));
  for (float& x : v) x = static_cast<float>(value(rng));
  const VolumeGrid grid(size, std::move(v), Affine3{});
  const TransferFunction tf({{0.0, {{1, 1, 1}}}, {100.0, {{1, 1, 1}}}},
                            {{0.0, 0.0}, {87.5, 0.0}, {87.51, 0.5}, {100.0, 0.5}});
  const TransferTable table(tf, 0.5);
  const BrickMap bricks(grid);
  const CellMask mask(grid, bricks, table);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  int shown = 0, clear = 0;
  for (int n = 0; n < 40000; ++n) {
    float p[3];
    for (int a = 0; a < 3; ++a) {
      const float hi = static_cast<float>(size[a] - 1);
      p[a] = n % 5 == 0 ? hi : n % 5 == 1 ? std::floor(unit(rng) * hi) : unit(rng) * hi;  // faces, voxels, anywhere
    }
    int c[3];
    for (int a = 0; a < 3; ++a) c[a] = std::min(static_cast<int>(p[a]), static_cast<int>(size[a]) - 2);
    float lo = grid.at(c[0], c[1], c[2]), hi = lo;
    for (int corner = 1; corner < 8; ++corner) {
      const float x = grid.at(c[0] + (corner & 1), c[1] + ((corner >> 1) & 1), c[2] + (corner >> 2));
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
    const bool expected = table.any_opacity(lo, hi);
    ASSERT_EQ(mask.visible(p[0], p[1], p[2]), expected) << p[0] << " " << p[1] << " " << p[2];
    ASSERT_EQ(mask.view().visible(p[0], p[1], p[2]), expected);
    (expected ? shown : clear) += 1;
  }
  EXPECT_GT(shown, 1000);  // both kinds of cell are exercised
  EXPECT_GT(clear, 1000);
}

TEST(March, CeilingMatchesTheStandardOne) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> wide(-1e7, 1e7), narrow(-3.0, 3.0);
  const double special[] = {0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 2.0 - 1e-16, 1e15 + 0.5, 4503599627370495.5,
                            4503599627370497.0, 1e300, -1e300, std::numeric_limits<double>::infinity()};
  for (const double v : special) EXPECT_EQ(ceil_of(v), std::ceil(v)) << v;
  for (int n = 0; n < 100000; ++n) {
    const double v = n % 2 ? wide(rng) : narrow(rng);
    ASSERT_EQ(ceil_of(v), std::ceil(v)) << v;  // == also holds for -0 against 0
  }
  EXPECT_TRUE(std::isnan(ceil_of(std::numeric_limits<double>::quiet_NaN())));
}

TEST(March, ClampToExtentMatchesTheStandardOne) {
  const float values[] = {-1.0f, -0.0f, 0.0f, 1e-30f, 0.5f, 10.0f, 10.5f, 1e30f};
  for (const float v : values) EXPECT_EQ(clamp_to_extent(v, 10.0f), std::clamp(v, 0.0f, 10.0f)) << v;
}

TEST(TransferTable, FollowsASharpRampOverASixteenBitSpan) {
  // Colours over 0..64000, opacity rising from 0 to 0.5 between 1000 and
  // 1100: the table must follow the ramp, written out here, to a small part
  // of its height (a 4096-entry table over the span has 15.6 values an
  // entry, and its nearest entry missed it by up to 0.08). The ramp spans 256
  // entries or more, so a value takes its nearest one: within half an entry
  // of a 256-entry segment, 1/512 of the colour's rise and of the step
  // opacity's steepest rise (0.5 / sqrt(0.5) per unit of the ramp).
  const TransferFunction tf({{0.0, {{0, 0, 0}}}, {1000.0, {{0, 0, 0}}}, {1100.0, {{1, 1, 1}}}, {64000.0, {{1, 1, 1}}}},
                            {{0.0, 0.0}, {1000.0, 0.0}, {1100.0, 0.5}, {64000.0, 0.5}});
  const auto ramp = [](double v) { return v <= 1000 ? 0.0 : v >= 1100 ? 1.0 : (v - 1000) / 100; };
  const double step = 0.5;
  const TransferTable table(tf, step);
  EXPECT_GT(table.size(), TransferTable::kMinSize);
  EXPECT_LE(table.size(), TransferTable::kMaxSize);
  EXPECT_FALSE(table.blends());
  for (double v = 900; v <= 1200; v += 0.37) {
    const TransferTable::Entry e = table.entry(table.place(static_cast<float>(v)));
    const double alpha = 1 - std::pow(1 - 0.5 * ramp(v), step);
    EXPECT_NEAR(e.alpha, alpha, 0.5 * 0.5 / std::sqrt(0.5) / 512) << "at " << v;
    EXPECT_NEAR(e.r, ramp(v), 1.0 / 512) << "at " << v;
  }
  // The common 8-bit maps keep a small table.
  const TransferFunction mri({{20.0, {{1, 1, 1}}}, {140.0, {{1, 1, 1}}}}, {{22.0, 0.0}, {34.0, 0.2}, {48.0, 0.0}, {120.0, 0.8}});
  EXPECT_LE(TransferTable(mri, step).size(), 2 * TransferTable::kMinSize);
}

// A ramp one value wide in a map over a 16-bit range (opacity 0 at 1000, 0.8
// at 1001): the table, at the most entries it may have, is linear between
// entries a quarter apart, with 1000 and 1001 on entries, so it follows the
// ramp written out here up to the curvature of the step correction
// 1 - (1 - a)^step between entries. Its nearest entry gave opacity 0 for a
// voxel of 1000.1 (exactly 0.08 a voxel). Points far off with no opacity,
// which only widen the span, change it little: the 1-wide ramp then spans two
// entries, not four (nearest entries changed alpha by up to 0.5 so).
TEST(TransferTable, FollowsARampOneValueWideOverASixteenBitSpan) {
  const auto opacity = [](double v) { return v <= 1000 ? 0.0 : v >= 1001 ? 0.8 : 0.8 * (v - 1000); };
  const double step = 0.5;
  for (const double far : {0.0, -65535.0}) {
    SCOPED_TRACE(::testing::Message() << "a point at " << far);
    const TransferFunction tf({{far, {{1, 0, 0}}}, {65535.0, {{1, 0, 0}}}},
                              {{far, 0.0}, {1000.0, 0.0}, {1001.0, 0.8}, {65535.0, 0.8}});
    const TransferTable table(tf, step);
    EXPECT_LE(table.size(), TransferTable::kMaxSize);
    EXPECT_TRUE(table.blends()) << "a ramp narrower than 256 entries at the table's limit";
    double worst = 0;
    for (double v = 998; v <= 1003; v += 0.01) {
      const double exact = 1 - std::pow(1 - opacity(v), step);
      const float alpha = table.alpha(table.place(static_cast<float>(v)));
      worst = std::max(worst, std::abs(alpha - exact));
      EXPECT_NEAR(table.entry(table.place(static_cast<float>(v))).alpha, alpha, 1e-7);
    }
    EXPECT_LT(worst, far == 0 ? 1e-2 : 3e-2);
    // The auditor's voxel of 1000.1.
    EXPECT_NEAR(table.alpha(table.place(1000.1f)), 1 - std::pow(1 - 0.08, step), far == 0 ? 2e-3 : 5e-3);
    // Where the opacity is zero it stays exactly zero (empty space is skipped by that).
    EXPECT_EQ(table.alpha(table.place(999.999f)), 0.0f);
    EXPECT_FALSE(table.any_opacity(0.0f, 999.99f));
    EXPECT_TRUE(table.any_opacity(0.0f, 1000.01f));
  }
}

}  // namespace
}  // namespace deflect
