// Property tests of one deflector and of a deflector field, against independent
// answers: the formula written out here, finite differences, brute-force composition.
#include <gtest/gtest.h>

#include <random>

#include "core/deflector_field.h"

namespace deflect {
namespace {

template <std::size_t N>
Vec<N> random_vec(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Vec<N> v;
  for (std::size_t i = 0; i < N; ++i) v[i] = u(rng);
  return v;
}

// A deflector with |G|/R uniformly below the foldover bound.
template <std::size_t N>
DeflectorN<N> random_deflector(std::mt19937_64& rng, double max_strength = 0.64) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  DeflectorN<N> d;
  d.center = random_vec<N>(rng, -2, 2);
  d.radius = 0.2 + 1.5 * u(rng);
  d.gravity = normalize(random_vec<N>(rng, -1, 1)) * (max_strength * u(rng) * d.radius);
  return d;
}

// T written independently of the library, straight from the paper's definition.
template <std::size_t N>
Vec<N> reference_transform(const DeflectorN<N>& d, const Vec<N>& p) {
  double r2 = 0;
  for (std::size_t i = 0; i < N; ++i) r2 += (p[i] - d.center[i]) * (p[i] - d.center[i]);
  const double R2 = d.radius * d.radius;
  if (r2 > R2) return p;
  const double s = (1 - r2 / R2) * (1 - r2 / R2);
  Vec<N> q = p;
  for (std::size_t i = 0; i < N; ++i) q[i] += d.gravity[i] * s;
  return q;
}

template <std::size_t N>
Vec<N> brute_force_composite(const std::vector<DeflectorN<N>>& ds, Vec<N> p) {
  for (const auto& d : ds) p = reference_transform(d, p);
  return p;
}

template <typename T>
class DeflectorDims : public ::testing::Test {};
using Dims = ::testing::Types<std::integral_constant<std::size_t, 2>, std::integral_constant<std::size_t, 3>>;
TYPED_TEST_SUITE(DeflectorDims, Dims);

TYPED_TEST(DeflectorDims, MatchesFormulaAndIsLocal) {
  constexpr std::size_t N = TypeParam::value;
  std::mt19937_64 rng(1);
  for (int k = 0; k < 2000; ++k) {
    const auto d = random_deflector<N>(rng);
    const Vec<N> p = random_vec<N>(rng, -4, 4);
    const Vec<N> q = d.transform(p), ref = reference_transform(d, p);
    for (std::size_t i = 0; i < N; ++i) EXPECT_NEAR(q[i], ref[i], 1e-14);
    if (!d.contains(p)) {
      EXPECT_EQ(q, p);  // requirement 1: locality
    }
  }
}

TYPED_TEST(DeflectorDims, CentreGoesToCentrePlusGravityAndNothingMovesFarther) {
  constexpr std::size_t N = TypeParam::value;
  std::mt19937_64 rng(2);
  for (int k = 0; k < 2000; ++k) {
    const auto d = random_deflector<N>(rng);
    const Vec<N> c = d.transform(d.center), expected = d.center + d.gravity;
    for (std::size_t i = 0; i < N; ++i) EXPECT_NEAR(c[i], expected[i], 1e-14);  // requirement 4
    const Vec<N> p = d.center + random_vec<N>(rng, -1, 1) * d.radius;
    if (p == d.center) continue;
    EXPECT_LT(length(d.transform(p) - p), length(d.gravity) + 1e-15);
  }
}

TYPED_TEST(DeflectorDims, ContinuousWithVanishingDerivativeOnTheSphere) {
  constexpr std::size_t N = TypeParam::value;
  std::mt19937_64 rng(3);
  for (int k = 0; k < 500; ++k) {
    const auto d = random_deflector<N>(rng);
    const Vec<N> dir = normalize(random_vec<N>(rng, -1, 1));
    const Vec<N> inside = d.center + dir * (d.radius * (1 - 1e-7));
    // Requirement 3 (C1): displacement and Jacobian - I both vanish at r = R.
    EXPECT_LT(length(d.transform(inside) - inside), 1e-12 * (1 + length(d.gravity)));
    const Mat<N> j = d.jacobian(inside);
    for (std::size_t r = 0; r < N; ++r)
      for (std::size_t c = 0; c < N; ++c) EXPECT_NEAR(j(r, c), r == c ? 1.0 : 0.0, 1e-6);
  }
}

// Requirement 2: one-to-one under the bound. Along each chord parallel to G the
// 1-D map must be strictly increasing; past the bound some chord folds.
TYPED_TEST(DeflectorDims, OneToOneExactlyUnderTheBound) {
  constexpr std::size_t N = TypeParam::value;
  std::mt19937_64 rng(4);
  const auto min_chord_slope = [](const DeflectorN<N>& d) {
    const Vec<N> g = normalize(d.gravity);
    double worst = 1e300;
    for (int s = 0; s <= 2000; ++s) {
      const double v = -d.radius + 2 * d.radius * s / 2000.0;
      const Vec<N> p = d.center + g * v, q = d.center + g * (v + 1e-6);
      worst = std::min(worst, dot(d.transform(q) - d.transform(p), g) / 1e-6);
    }
    return worst;
  };
  for (int k = 0; k < 200; ++k) {
    auto d = random_deflector<N>(rng);
    d.gravity = normalize(d.gravity) * (0.99 * kFoldoverBound * d.radius);
    EXPECT_GT(min_chord_slope(d), 0.0);
    d.gravity = normalize(d.gravity) * (1.05 * kFoldoverBound * d.radius);
    EXPECT_LT(min_chord_slope(d), 0.0);
    EXPECT_TRUE(d.folds_over());
  }
}

TYPED_TEST(DeflectorDims, JacobianMatchesFiniteDifferences) {
  constexpr std::size_t N = TypeParam::value;
  std::mt19937_64 rng(5);
  for (int k = 0; k < 1000; ++k) {
    const auto d = random_deflector<N>(rng);
    const Vec<N> p = d.center + random_vec<N>(rng, -0.7, 0.7) * d.radius;
    const Mat<N> j = d.jacobian(p);
    const double h = 1e-6 * d.radius;
    for (std::size_t c = 0; c < N; ++c) {
      Vec<N> e{};
      e[c] = h;
      const Vec<N> fd = (reference_transform(d, p + e) - reference_transform(d, p - e)) / (2 * h);
      for (std::size_t r = 0; r < N; ++r) EXPECT_NEAR(j(r, c), fd[r], 1e-6);
    }
  }
}

TYPED_TEST(DeflectorDims, InverseRoundTripsTo1e12) {
  constexpr std::size_t N = TypeParam::value;
  std::mt19937_64 rng(6);
  for (int k = 0; k < 5000; ++k) {
    const auto d = random_deflector<N>(rng, 0.6494);
    const Vec<N> p = d.center + random_vec<N>(rng, -1.1, 1.1) * d.radius;
    const Vec<N> back = d.inverse(reference_transform(d, p));
    EXPECT_LT(length(back - p), 1e-12 * d.radius) << "strength " << d.strength();
    const Vec<N> q = d.center + random_vec<N>(rng, -1, 1) * d.radius;
    EXPECT_LT(length(reference_transform(d, d.inverse(q)) - q), 1e-12 * d.radius);
  }
}

std::vector<Deflector> random_field(std::mt19937_64& rng, int n, double spread) {
  std::vector<Deflector> ds;
  for (int k = 0; k < n; ++k) {
    auto d = random_deflector<3>(rng);
    d.center = random_vec<3>(rng, -spread, spread);
    ds.push_back(d);
  }
  return ds;
}

TEST(DeflectorField, CompositeMatchesBruteForce) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const auto ds = random_field(rng, 1 + trial * 5, 3.0);
    const DeflectorField field(ds);
    for (int k = 0; k < 500; ++k) {
      const Vec3 p = random_vec<3>(rng, -4, 4);
      const Vec3 q = field.transform(p), ref = brute_force_composite(ds, p);
      EXPECT_LT(length(q - ref), 1e-12);
      // Primary: the smallest index whose field holds p.
      std::uint32_t primary = DeflectorField::kNone;
      for (std::uint32_t i = 0; i < ds.size() && primary == DeflectorField::kNone; ++i)
        if (length(p - ds[i].center) <= ds[i].radius) primary = i;
      EXPECT_EQ(field.primary(p), primary);
    }
  }
}

// Past 27/32 (allowed only with --allow-foldover) a field can push points out
// of its own ball, into later fields its ball does not meet; T_all must still
// apply them. And 27/32 is where that starts: below it, no point leaves.
TEST(DeflectorField, FieldsStrongEnoughToPushPointsOutStillComposeInOrder) {
  // The audit's case: T_0 sends the origin to (1.5, 0, 0), inside field 1.
  const std::vector<Deflector> pair = {{{{0, 0, 0}}, {{1.5, 0, 0}}, 1.0}, {{{2.5, 0, 0}}, {{0, 0.5, 0}}, 1.2}};
  const Vec3 origin{{0, 0, 0}};
  EXPECT_LT(length(DeflectorField(pair).transform(origin) - brute_force_composite(pair, origin)), 1e-15);
  EXPECT_GT(brute_force_composite(pair, origin)[1], 0.04) << "field 1 acted";
  std::mt19937_64 rng(11);
  for (const double strength : {0.8, 0.9, 1.5, 3.0}) {
    SCOPED_TRACE(strength);
    std::vector<Deflector> ds = random_field(rng, 40, 3.0);
    for (auto& d : ds) d.gravity = d.gravity * (strength * d.radius / length(d.gravity));
    const DeflectorField field(ds);
    for (int k = 0; k < 2000; ++k) {
      const Vec3 p = random_vec<3>(rng, -4, 4);
      EXPECT_LT(length(field.transform(p) - brute_force_composite(ds, p)), 1e-12);
    }
  }
  // On the axis of G the point R/3 ahead of the centre goes furthest out.
  const auto furthest = [](double g) {
    double most = 0;
    for (int k = 0; k <= 200000; ++k) {
      const double x = -1.0 + 2.0 * k / 200000;
      most = std::max(most, std::abs(x + g * (1 - x * x) * (1 - x * x)));
    }
    return most;
  };
  EXPECT_LE(furthest(27.0 / 32.0), 1.0 + 1e-12);
  EXPECT_GT(furthest(27.0 / 32.0 * 1.001), 1.0);
  EXPECT_EQ((Deflector{{{0, 0, 0}}, {{27.0 / 32.0, 0, 0}}, 1.0}).image_radius(), 1.0);
  EXPECT_EQ((Deflector{{{0, 0, 0}}, {{0, 0.9, 0}}, 1.0}).image_radius(), 1.9);
}

// Where a ray passes through a field, also for balls far smaller than their
// distance from the ray's origin (radius 1e-9 is a valid scene value): the
// textbook discriminant lost R^2 against |origin - C|^2 and missed them.
TEST(Deflector, RayOverlapOfTinyAndOrdinaryBalls) {
  for (const double r : {1.0, 1e-3, 1e-8, 1e-9}) {
    SCOPED_TRACE(r);
    const Deflector d{{{1, 0, 0}}, {{0, 0.1 * r, 0}}, r};
    const double offset = 0.6 * r;  // the ray passes 0.6 R from the centre
    for (const Vec3& dir : {Vec3{{0, 0, -1}}, Vec3{{0, 0, -3}}}) {
      const auto o = d.ray_overlap({{{1, offset, 5}}, dir});
      ASSERT_TRUE(o.has_value());
      const double half = std::sqrt(r * r - offset * offset) / length(dir), mid = 5 / length(dir);
      const double slack = 1e-6 * half + 4e-15;  // a few ulps of 5
      EXPECT_NEAR(o->lo, mid - half, slack);
      EXPECT_NEAR(o->hi, mid + half, slack);
    }
    EXPECT_FALSE(d.ray_overlap({{{1, 1.01 * r, 5}}, {{0, 0, -1}}}).has_value()) << "passes outside";
  }
}

// Fields spread wider than any grid can hold (1e200 apart, far past what the
// scene loader accepts) still answer exactly, through the BVH.
TEST(DeflectorField, FieldsTooFarApartForTheGridStillAnswer) {
  const std::vector<Deflector> ds = {{{{-1e200, 0, 0}}, {{0, 0.3, 0}}, 1.0},
                                     {{{0, 0, 0}}, {{0.2, 0, 0}}, 1.0},
                                     {{{1e200, 0, 0}}, {{0, 0, 0.3}}, 1.0}};
  const DeflectorField field(ds);
  for (const Vec3& p : {Vec3{{0.3, 0.1, 0}}, Vec3{{1e200, 0.2, 0}}, Vec3{{5, 5, 5}}}) {
    EXPECT_EQ(field.transform(p), brute_force_composite(ds, p));
  }
  EXPECT_EQ(field.primary(Vec3{{1e200, 0.5, 0}}), 2u);
  const std::vector<Deflector2> flat = {{{{-1e300, 0}}, {{0.3, 0}}, 1.0}, {{{1e300, 0}}, {{0, 0.3}}, 2.0}};
  const DeflectorField2 field2(flat);
  EXPECT_EQ(field2.transform(Vec2{{1e300, 0.5}}), flat[1].transform(Vec2{{1e300, 0.5}}));
}

TEST(DeflectorField, OverlapListsMatchBruteForce) {
  std::mt19937_64 rng(8);
  const auto ds = random_field(rng, 300, 6.0);
  const DeflectorField field(ds);
  for (std::uint32_t i = 0; i < ds.size(); ++i) {
    std::vector<std::uint32_t> later, earlier;
    for (std::uint32_t j = 0; j < ds.size(); ++j) {
      const bool meet = length(ds[i].center - ds[j].center) <= ds[i].radius + ds[j].radius;
      if (meet && j > i) later.push_back(j);
      if (meet && j < i) earlier.insert(earlier.begin(), j);
    }
    EXPECT_EQ(field.later_overlaps(i), later);
    EXPECT_EQ(field.earlier_overlaps(i), earlier);
  }
}

// The overlap lists grow with the square of a pile's size (20,000 fields on
// one spot took 1.9 GB): past the cap the field refuses to be built. n fields
// on one spot overlap in n (n - 1) / 2 pairs.
TEST(DeflectorField, PilesPastTheOverlapCapAreRefused) {
  const std::vector<Deflector> pile(14, Deflector{{{0, 0, 0}}, {{0.1, 0, 0}}, 1.0});  // 91 pairs
  EXPECT_EQ(DeflectorField(pile, 91).later_overlaps(0).size(), 13u);
  EXPECT_THROW(DeflectorField(pile, 90), TooManyOverlaps);
  EXPECT_EQ(DeflectorField::kMaxOverlaps, 20'000'000u);
}

TEST(DeflectorField, JacobianIsTheProductAlongTheChain) {
  std::mt19937_64 rng(9);
  const auto ds = random_field(rng, 40, 1.5);
  const DeflectorField field(ds);
  for (int k = 0; k < 300; ++k) {
    const Vec3 p = random_vec<3>(rng, -2, 2);
    const Mat3 j = field.jacobian(p);
    const double h = 1e-6;
    for (std::size_t c = 0; c < 3; ++c) {
      Vec3 e{};
      e[c] = h;
      const Vec3 fd = (brute_force_composite(ds, p + e) - brute_force_composite(ds, p - e)) / (2 * h);
      for (std::size_t r = 0; r < 3; ++r) EXPECT_NEAR(j(r, c), fd[r], 2e-5 * (1 + std::abs(fd[r])));
    }
  }
}

TEST(DeflectorField, InverseRoundTrips) {
  std::mt19937_64 rng(10);
  for (int trial = 0; trial < 10; ++trial) {
    const auto ds = random_field(rng, 30, 2.0);
    const DeflectorField field(ds);
    for (int k = 0; k < 500; ++k) {
      const Vec3 p = random_vec<3>(rng, -3, 3);
      EXPECT_LT(length(field.inverse(brute_force_composite(ds, p)) - p), 1e-11);
      EXPECT_LT(length(field.transform(field.inverse(p)) - p), 1e-11);
    }
  }
}

TEST(DeflectorField, TwoDimensionalFieldMatchesBruteForce) {
  std::mt19937_64 rng(11);
  std::vector<Deflector2> ds;
  for (int k = 0; k < 50; ++k) ds.push_back(random_deflector<2>(rng));
  const DeflectorField2 field(ds);
  for (int k = 0; k < 2000; ++k) {
    const Vec2 p = random_vec<2>(rng, -3, 3);
    EXPECT_LT(length(field.transform(p) - brute_force_composite(ds, p)), 1e-12);
    EXPECT_LT(length(field.inverse(field.transform(p)) - p), 1e-11);
  }
}

}  // namespace
}  // namespace deflect
