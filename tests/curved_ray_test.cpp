// The curved-ray split and the flattening bound, checked against dense sampling.
#include <gtest/gtest.h>

#include <random>

#include "core/curved_ray.h"

namespace deflect {
namespace {

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return normalize(Vec3{{n(rng), n(rng), n(rng)}});
}

std::vector<Deflector> random_field(std::mt19937_64& rng, int n, double spread, double strength) {
  std::uniform_real_distribution<double> u(-spread, spread), r(0.3, 1.2), s(0.0, strength);
  std::vector<Deflector> ds;
  for (int k = 0; k < n; ++k) {
    Deflector d;
    d.center = {{u(rng), u(rng), u(rng)}};
    d.radius = r(rng);
    d.gravity = random_unit(rng) * (s(rng) * d.radius);
    ds.push_back(d);
  }
  return ds;
}

// A ray from a random point 6 from the origin (moved by `shift`), aimed at the
// origin give or take `wobble`: through the middle of random_field's cluster.
Ray ray_at_cluster(std::mt19937_64& rng, double wobble, const Vec3& shift = {}) {
  const Vec3 origin = random_unit(rng) * -6.0 + shift;
  return {origin, normalize(Vec3{{0, 0, 0}} - origin + random_unit(rng) * wobble)};
}

// One curved part of a ray through a random field, for the tests that look at
// parts one by one.
struct CurvedPart {
  int trial;
  const std::vector<Deflector>& deflectors;
  const DeflectorField& field;
  const Ray& aimed;
  const CurvedRay& curved;
  const CurvedRayScratch& scratch;
  const RayPart& part;
};

// Each curved part of `trials` rays aimed through random fields of 10
// deflectors (random_field's spread `spread`, strength 0.64), the fields and
// rays drawn in that order, to visit(const CurvedPart&).
template <typename Visit>
void for_each_curved_part(std::mt19937_64& rng, int trials, double spread, Visit&& visit) {
  for (int trial = 0; trial < trials; ++trial) {
    const auto ds = random_field(rng, 10, spread, 0.64);
    const DeflectorField field(ds);
    const Ray aimed = ray_at_cluster(rng, 0.5);
    CurvedRayScratch scratch;
    const CurvedRay curved(field, aimed, {0.0, 12.0}, scratch);
    for (const RayPart& part : curved.parts())
      if (part.curved) visit(CurvedPart{trial, ds, field, aimed, curved, scratch, part});
  }
}

// Distance from point p to the polyline.
double distance_to_polyline(const Vec3& p, const std::vector<PolylineVertex>& poly) {
  double best = 1e300;
  for (std::size_t k = 0; k + 1 < poly.size(); ++k) {
    const Vec3 a = poly[k].q, ab = poly[k + 1].q - a;
    const double l2 = length_squared(ab);
    const double f = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, length(p - (a + ab * f)));
  }
  return best;
}

TEST(CurvedRay, StraightPartsLieOutsideEveryFieldAndPartsTileTheRange) {
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 50; ++trial) {
    const auto ds = random_field(rng, 20, 3.0, 0.6);
    const DeflectorField field(ds);
    const Ray ray{{{-8, 0.3, 0.1}}, normalize(Vec3{{1, 0.05 * trial - 1, 0.02}})};
    CurvedRayScratch scratch;
    const CurvedRay curved(field, ray, {0.0, 20.0}, scratch);
    double cursor = 0.0;
    for (const RayPart& part : curved.parts()) {
      EXPECT_DOUBLE_EQ(part.range.lo, cursor);
      cursor = part.range.hi;
      if (part.curved) continue;
      for (int s = 1; s < 100; ++s) {
        const Vec3 p = ray.at(part.range.lo + part.range.length() * s / 100.0);
        for (const auto& d : ds) EXPECT_FALSE(length(p - d.center) < d.radius * (1 - 1e-9));
      }
    }
    EXPECT_DOUBLE_EQ(cursor, 20.0);
  }
}

TEST(CurvedRay, FlatteningStaysWithinToleranceOfDenselySampledCurve) {
  std::mt19937_64 rng(22);
  for (const double eps : {1e-2, 1e-3, 1e-4}) {
    for (int trial = 0; trial < 30; ++trial) {
      const auto ds = random_field(rng, 8, 1.0, 0.64);
      const DeflectorField field(ds);
      const Ray aimed = ray_at_cluster(rng, 0.5, Vec3{{0.1, 0.2, 0.3}});
      CurvedRayScratch scratch;
      const CurvedRay curved(field, aimed, {0.0, 12.0}, scratch);
      for (const RayPart& part : curved.parts()) {
        if (!part.curved) continue;
        std::vector<PolylineVertex> poly;
        const FlattenStats stats = curved.flatten(part, {eps, 0.0}, 1u << 20, poly);
        ASSERT_FALSE(stats.truncated);
        ASSERT_EQ(poly.size(), stats.pieces + 1);
        // Dense samples of the true curve, composed deflector by deflector here.
        double worst = 0;
        for (int s = 0; s <= 4000; ++s) {
          Vec3 p = aimed.at(part.range.lo + part.range.length() * s / 4000.0);
          for (const auto& d : ds) p = d.transform(p);
          worst = std::max(worst, distance_to_polyline(p, poly));
        }
        EXPECT_LE(worst, eps) << "pieces " << stats.pieces;
      }
    }
  }
}

// The bound over any sub-interval, against |q''| sampled by central differences
// of the true curve (composed deflector by deflector here), and its tightness
// where one deflector acts on the straight line (there it is exact).
TEST(CurvedRay, CurvatureBoundHoldsOnSubintervalsAgainstSampledSecondDerivative) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked = 0, single = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const auto ds = random_field(rng, trial % 3 == 0 ? 1 : 6, 0.8, 0.64);
    const DeflectorField field(ds);
    const Ray aimed = ray_at_cluster(rng, 0.6);
    CurvedRayScratch scratch;
    const CurvedRay curved(field, aimed, {0.0, 12.0}, scratch);
    const auto q = [&](double t) {
      Vec3 p = aimed.at(t);
      for (const auto& d : ds) p = d.transform(p);
      return p;
    };
    for (const RayPart& part : curved.parts()) {
      if (!part.curved) continue;
      for (int k = 0; k < 20; ++k) {
        // Sub-intervals from a thousandth of the part to all of it.
        const double len = part.range.length() * std::pow(10.0, -3.0 * unit(rng));
        const double t0 = part.range.lo + (part.range.length() - len) * unit(rng), t1 = t0 + len;
        const double bound = curved.curvature_bound(part, t0, t1);
        // Central differences: truncation error ~ step^2 |q''''|, rounding ~ 1e-16 |q| / step^2.
        const double step = 1e-5;
        double sampled = 0;
        for (int s = 1; s < 200; ++s) {
          const double t = t0 + step + (len - 2 * step) * s / 200.0;
          const Vec3 second = (q(t + step) - q(t) * 2.0 + q(t - step)) / (step * step);
          sampled = std::max(sampled, length(second));
        }
        EXPECT_LE(sampled, bound * (1 + 1e-4) + 1e-4)
            << "trial " << trial << " [" << t0 << ", " << t1 << "]";
        ++checked;
        if (ds.size() == 1 && len < 0.01 * part.range.length()) {
          // Exact along the line: on a short piece the bound is |q''| itself.
          EXPECT_LE(bound, sampled * 1.05 + 1e-3) << "trial " << trial;
          ++single;
        }
      }
    }
  }
  EXPECT_GT(checked, 200);
  EXPECT_GT(single, 20);
}

TEST(CurvedRay, FlattenerVerticesAndPointsAreTheFieldsTransform) {
  std::mt19937_64 rng(24);
  for_each_curved_part(rng, 30, 1.0, [](const CurvedPart& c) {
    const RayPart& part = c.part;
    std::vector<PolylineVertex> whole;
    const FlattenStats stats = c.curved.flatten(part, {1e-3, 0.0}, 1u << 20, whole);
    PartFlattener lazy(c.curved, part, {1e-3, 0.0}, 1u << 20);
    std::size_t k = 0;
    do {
      ASSERT_LT(k, whole.size());
      EXPECT_EQ(lazy.vertex().t, whole[k].t);
      const Vec3 want = c.field.transform(c.aimed.at(whole[k].t));
      EXPECT_LE(length(whole[k].q - want), 1e-12);
      EXPECT_LE(length(lazy.point(whole[k].t) - want), 1e-12);
      ++k;
    } while (lazy.next());
    EXPECT_EQ(k, whole.size());
    EXPECT_EQ(lazy.stats().pieces, stats.pieces);
    EXPECT_DOUBLE_EQ(whole.front().t, part.range.lo);
    EXPECT_DOUBLE_EQ(whole.back().t, part.range.hi);
    // Outside the part the flattener's point is still T_all.
    const double outside = part.range.hi + 0.37;
    EXPECT_LE(length(lazy.point(outside) - c.field.transform(c.aimed.at(outside))), 1e-12);
  });
}

// Each candidate's reach, the range of t outside which piece_bound skips it:
// there the point, as the earlier candidates leave it, is outside its ball.
// Densely overlapping strong fields, so earlier deflectors do move points
// towards later balls (a reach from the straight line alone would fail here).
TEST(CurvedRay, CandidatesCannotActOutsideTheirReach) {
  std::mt19937_64 rng(26);
  int outside = 0, moved_in = 0;
  for_each_curved_part(rng, 60, 0.8, [&](const CurvedPart& c) {
    const RayPart& part = c.part;
    const PartFlattener flat(c.curved, part, {1e-3, 0.0}, 1u << 20);  // collects the candidates
    const auto& cands = c.scratch.candidates;
    for (int s = 0; s <= 2000; ++s) {
      const double t = part.range.lo + part.range.length() * s / 2000.0;
      Vec3 p = c.aimed.at(t);
      for (const auto& cand : cands) {
        const Deflector& d = c.deflectors[cand.deflector];
        const bool in = length(p - d.center) < d.radius;
        if (t < cand.reach_lo || t > cand.reach_hi) {
          EXPECT_FALSE(in) << "trial " << c.trial << " t " << t;
          ++outside;
        }
        // Carried into the ball by earlier deflectors from a line point outside it.
        moved_in += in && length(c.aimed.at(t) - d.center) > d.radius;
        p = d.transform(p);
      }
      EXPECT_LE(length(p - c.field.transform(c.aimed.at(t))), 1e-12);
    }
  });
  EXPECT_GT(outside, 10000);
  EXPECT_GT(moved_in, 100);
}

// With target boxes, a chord is either within the tolerance of the curve or
// clear: the curve along it stays outside every box.
TEST(CurvedRay, ClearChordsKeepTheCurveOutsideTheTargets) {
  std::mt19937_64 rng(25);
  std::uniform_real_distribution<double> u(-1.0, 1.0), size(0.05, 0.8);
  const double eps = 1e-3;
  int clear = 0, tight = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const auto ds = random_field(rng, 6, 1.0, 0.64);
    const DeflectorField field(ds);
    std::vector<TargetBox> targets;
    for (int k = 0; k < 2; ++k) {
      const Vec3 c{{u(rng), u(rng), u(rng)}}, e = splat<3>(size(rng));
      targets.push_back({c - e, c + e});
    }
    const Ray aimed = ray_at_cluster(rng, 0.5);
    CurvedRayScratch scratch;
    const CurvedRay curved(field, aimed, {0.0, 12.0}, scratch);
    const auto inside = [&](const Vec3& p) {
      for (const auto& b : targets)
        if (p[0] >= b.lo[0] && p[1] >= b.lo[1] && p[2] >= b.lo[2] && p[0] <= b.hi[0] && p[1] <= b.hi[1] &&
            p[2] <= b.hi[2])
          return true;
      return false;
    };
    for (const RayPart& part : curved.parts()) {
      if (!part.curved) continue;
      PartFlattener flat(curved, part, {eps, 0.0}, 1u << 20, &targets);
      for (PolylineVertex a = flat.vertex(); flat.next(); a = flat.vertex()) {
        const PolylineVertex b = flat.vertex();
        const std::vector<PolylineVertex> chord{a, b};
        double worst = 0;
        bool entered = false;
        for (int s = 0; s <= 400; ++s) {
          Vec3 p = aimed.at(a.t + (b.t - a.t) * s / 400.0);
          for (const auto& d : ds) p = d.transform(p);
          worst = std::max(worst, distance_to_polyline(p, chord));
          entered = entered || inside(p);
        }
        if (flat.clear()) {
          EXPECT_FALSE(entered) << "trial " << trial;
          ++clear;
        } else {
          EXPECT_LE(worst, eps) << "trial " << trial;
          ++tight;
        }
      }
    }
  }
  EXPECT_GT(clear, 20);
  EXPECT_GT(tight, 200);
}

// The stretch where the curve can reach a target allows for the push of the
// deflectors: a line that passes under a box, bent up into it, is flattened
// (not cleared) where the curve is inside; a part far from the box is one
// clear chord.
TEST(CurvedRay, ClearStretchesAllowForTheDeflectorsPush) {
  const DeflectorField field(std::vector<Deflector>{{{{0, 0, 0}}, {{0, 0.4, 0}}, 1.0}});
  const std::vector<TargetBox> box{{{{-0.2, 0.3, -0.2}}, {{0.2, 0.5, 0.2}}}};
  const auto inside = [&](const Vec3& p) {
    return p[0] >= box[0].lo[0] && p[1] >= box[0].lo[1] && p[2] >= box[0].lo[2] && p[0] <= box[0].hi[0] &&
           p[1] <= box[0].hi[1] && p[2] <= box[0].hi[2];
  };
  // y = 0.1 along x: the line stays under the box; the curve rises to 0.1 + 0.4 (1 - 0.01)^2.
  const Ray under{{{-3, 0.1, 0}}, {{1, 0, 0}}};
  CurvedRayScratch scratch;
  const CurvedRay curved(field, under, {0.0, 10.0}, scratch);
  ASSERT_EQ(curved.parts().size(), 3u);
  PartFlattener flat(curved, curved.parts()[1], {1e-4, 0.0}, 1u << 20, &box);
  int entering = 0, clear = 0;
  for (PolylineVertex a = flat.vertex(); flat.next(); a = flat.vertex()) {
    bool entered = false;
    for (int s = 0; s <= 200; ++s) entered = entered || inside(field.transform(under.at(a.t + (flat.vertex().t - a.t) * s / 200.0)));
    if (entered) {
      EXPECT_FALSE(flat.clear()) << "chord [" << a.t << ", " << flat.vertex().t << "]";
      ++entering;
    }
    clear += flat.clear();
  }
  EXPECT_GT(entering, 3);
  EXPECT_EQ(clear, 2);  // before and after the box

  // The same field seen from far off the box's side: one clear chord.
  const Ray aside{{{-3, 0.1, 0.8}}, {{1, 0, 0}}};
  const CurvedRay away(field, aside, {0.0, 10.0}, scratch);
  ASSERT_EQ(away.parts().size(), 3u);
  PartFlattener far(away, away.parts()[1], {1e-4, 0.0}, 1u << 20, &box);
  ASSERT_TRUE(far.next());
  EXPECT_TRUE(far.clear());
  EXPECT_DOUBLE_EQ(far.vertex().t, away.parts()[1].range.hi);
  EXPECT_FALSE(far.next());
}

TEST(CurvedRay, PiecesAdaptToCurvature) {
  // Weaker gravity needs fewer pieces for the same tolerance.
  const Ray ray{{{-3, 0.2, 0}}, {{1, 0, 0}}};
  std::size_t previous = 0;
  for (const double g : {0.05, 0.2, 0.6}) {
    const DeflectorField field(std::vector<Deflector>{{{{0, 0, 0}}, {{0, g, 0}}, 1.0}});
    CurvedRayScratch scratch;
    const CurvedRay curved(field, ray, {0.0, 10.0}, scratch);
    std::vector<PolylineVertex> poly;
    ASSERT_EQ(curved.parts().size(), 3u);
    const auto stats = curved.flatten(curved.parts()[1], {1e-4, 0.0}, 1u << 20, poly);
    EXPECT_GT(stats.pieces, previous);
    previous = stats.pieces;
  }
}

TEST(CurvedRay, PieceBudgetIsReported) {
  const DeflectorField field(std::vector<Deflector>{{{{0, 0, 0}}, {{0, 0.6, 0}}, 1.0}});
  const Ray ray{{{-3, 0.2, 0}}, {{1, 0, 0}}};
  CurvedRayScratch scratch;
  const CurvedRay curved(field, ray, {0.0, 10.0}, scratch);
  std::vector<PolylineVertex> poly;
  const auto stats = curved.flatten(curved.parts()[1], {1e-9, 0.0}, 8, poly);
  EXPECT_TRUE(stats.truncated);
  EXPECT_LE(stats.pieces, 8u);
}

}  // namespace
}  // namespace deflect
