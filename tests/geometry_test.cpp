// Shapes against answers worked out independently: closed-form hit distances,
// implicit functions written here (not the shapes' own code), brute-force
// marching of those implicits along random rays, finite-difference normals.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "geometry/polynomial.h"
#include "geometry/shapes.h"

namespace deflect {
namespace {

Vec3 v(double x, double y, double z) { return Vec3{{x, y, z}}; }
Ray ray(const Vec3& o, const Vec3& d) { return Ray{o, normalize(d)}; }
constexpr double kInf = std::numeric_limits<double>::infinity();

// Negative inside, zero on the surface. `sdf` marks true distance functions,
// whose gradient has length 1 away from creases.
struct Reference {
  std::function<double(const Vec3&)> f;
  bool sdf = true;
};

Vec3 fd_gradient(const Reference& r, const Vec3& p, double h = 1e-6) {
  Vec3 g;
  for (std::size_t i = 0; i < 3; ++i) {
    Vec3 e;
    e[i] = h;
    g[i] = (r.f(p + e) - r.f(p - e)) / (2 * h);
  }
  return g;
}

// --- implicit functions written independently of src/geometry ---
Reference sphere_ref(Vec3 c, double r) {
  return {[=](const Vec3& p) { return std::sqrt(length_squared(p - c)) - r; }};
}
double box_sdf(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 c = (lo + hi) * 0.5, e = (hi - lo) * 0.5;
  Vec3 q;
  for (std::size_t i = 0; i < 3; ++i) q[i] = std::abs(p[i] - c[i]) - e[i];
  const double outside = length(max(q, Vec3{}));
  return outside + std::min(std::max(q[0], std::max(q[1], q[2])), 0.0);
}
Reference box_ref(Vec3 lo, Vec3 hi) {
  return {[=](const Vec3& p) { return box_sdf(p, lo, hi); }};
}
// Coordinates in an orthonormal frame whose third axis is `axis`.
Vec3 local(const Vec3& p, const Vec3& c, const Vec3& axis) {
  const Vec3 w = normalize(axis);
  const Vec3 u = normalize(std::abs(w[0]) < 0.9 ? cross(w, v(1, 0, 0)) : cross(w, v(0, 1, 0)));
  const Vec3 vv = cross(w, u), d = p - c;
  return v(dot(d, u), dot(d, vv), dot(d, w));
}
Reference cylinder_ref(Vec3 c, Vec3 axis, double r, double h) {
  return {[=](const Vec3& p) {
    const Vec3 q = local(p, c, axis);
    const double dr = std::hypot(q[0], q[1]) - r, dh = std::abs(q[2]) - h / 2;
    return std::min(std::max(dr, dh), 0.0) + std::hypot(std::max(dr, 0.0), std::max(dh, 0.0));
  }};
}
// The quartic itself rather than a distance: independent of the code's hypot form.
Reference torus_ref(Vec3 c, Vec3 axis, double big, double small) {
  return {[=](const Vec3& p) {
            const Vec3 q = local(p, c, axis);
            const double s = length_squared(q) + big * big - small * small;
            return s * s - 4 * big * big * (q[0] * q[0] + q[1] * q[1]);
          },
          false};
}
Reference quadric_ref(std::array<double, 10> k) {
  return {[=](const Vec3& p) {
            const double x = p[0], y = p[1], z = p[2];
            return k[0] * x * x + k[1] * y * y + k[2] * z * z + k[3] * x * y + k[4] * x * z +
                   k[5] * y * z + k[6] * x + k[7] * y + k[8] * z + k[9];
          },
          false};
}
// The "max(k - |a - b|, 0)" form of the polynomial smooth minimum.
Reference metaballs_ref(std::vector<Metaballs::Ball> balls, double k) {
  return {[=](const Vec3& p) {
    double d = kInf;
    for (const auto& b : balls) {
      const double di = length(p - b.center) - b.radius;
      if (d == kInf || k == 0) {
        d = std::min(d, di);
      } else {
        const double h = std::max(k - std::abs(d - di), 0.0) / k;
        d = std::min(d, di) - h * h * k / 4;
      }
    }
    return d;
  }};
}
Reference op_ref(CsgOp op, Reference a, Reference b) {
  return {[=](const Vec3& p) {
            const double x = a.f(p), y = b.f(p);
            return op == CsgOp::Union ? std::min(x, y) : op == CsgOp::Intersection ? std::max(x, y) : std::max(x, -y);
          },
          a.sdf && b.sdf};
}

// First change of membership on `range`: fine march, then bisection.
std::optional<double> march(const Reference& r, const Ray& ray_, Interval range, double step) {
  double t = range.lo;
  const bool start = r.f(ray_.at(t)) < 0;
  while (t < range.hi) {
    const double tn = std::min(t + step, range.hi);
    if ((r.f(ray_.at(tn)) < 0) != start) {
      double a = t, b = tn;
      for (int i = 0; i < 80; ++i) {
        const double m = 0.5 * (a + b);
        ((r.f(ray_.at(m)) < 0) == start ? a : b) = m;
      }
      return 0.5 * (a + b);
    }
    t = tn;
  }
  return std::nullopt;
}

bool on_surface(const Reference& r, const Vec3& p, double tol = 1e-6) {
  return std::abs(r.f(p)) <= tol * length(fd_gradient(r, p));
}

struct Stats { int rays = 0, matched = 0, thin = 0; };

// intersect() against the marched reference; thin crossings the march steps over
// are accepted only if the reported point really is on the surface.
void compare(const Shape& s, const Reference& r, const Ray& ry, Interval range, Stats& st) {
  ++st.rays;
  const auto hit = s.intersect(ry, range);
  const auto ref = march(r, ry, range, 2e-3);
  EXPECT_TRUE(!hit || range.contains(*hit)) << *hit;
  if (ref && hit && std::abs(*hit - *ref) <= 1e-7) {
    ++st.matched;
    const Vec3 p = ry.at(*hit);
    const Vec3 g = fd_gradient(r, p);
    if (!r.sdf || std::abs(length(g) - 1) < 1e-4) {  // skip creases of distance functions
      EXPECT_GT(dot(s.normal(p), normalize(g)), 1 - 1e-6) << "normal at t=" << *hit;
    }
    return;
  }
  if (ref) {
    ASSERT_TRUE(hit) << "missed hit at t=" << *ref;
    EXPECT_LT(*hit, *ref) << "hit " << *hit << " reference " << *ref;
  }
  if (hit) {
    EXPECT_TRUE(on_surface(r, ry.at(*hit))) << "spurious hit at t=" << *hit;
    ++st.thin;
  }
}

// Random rays around a shape: most from outside aimed at it, some from within,
// with random [t0, t1]; also checks inside() and bounds() on random points.
void random_rays(const Shape& s, const Reference& r, Vec3 c, double size, unsigned seed, int n = 300) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), u01(0, 1);
  auto in_cube = [&] { return v(u(rng), u(rng), u(rng)) * size; };
  Stats st;
  for (int i = 0; i < n; ++i) {
    const bool from_inside = u01(rng) < 0.25;
    const Vec3 o = c + (from_inside ? in_cube() * 0.7 : normalize(in_cube()) * size * (1.5 + 2 * u01(rng)));
    const Ray ry = ray(o, c + in_cube() - o);
    const double t0 = u01(rng) < 0.5 ? 0.0 : u01(rng) * size;
    compare(s, r, ry, {t0, t0 + size * (0.5 + 5 * u01(rng))}, st);
  }
  EXPECT_GT(st.matched, n / 5);
  EXPECT_LE(st.thin, n / 50);
  const Bounds b = s.bounds();
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p = c + in_cube() * 1.5;
    const double f = r.f(p);
    if (std::abs(f) > 1e-6) {
      EXPECT_EQ(s.inside(p), f < 0) << p[0] << " " << p[1] << " " << p[2];
    }
    if (f < 0) {
      for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(p[k] >= b.lo[k] - 1e-9 && p[k] <= b.hi[k] + 1e-9);
    }
  }
}

// --- polynomial solver ---
Polynomial from_roots(std::initializer_list<double> roots) {
  Polynomial p;
  p.c[0] = 1;
  for (double r : roots) {  // multiply by (x - r)
    for (int k = p.degree + 1; k > 0; --k) p.c[k] = p.c[k - 1] - r * p.c[k];
    p.c[0] *= -r;
    ++p.degree;
  }
  return p;
}

TEST(Polynomial, QuarticRootsAndRange) {
  const Roots r = roots_in(from_roots({1, 2, 3, 4}), 0, 5);
  ASSERT_EQ(r.count, 4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.t[i], i + 1.0, 1e-12);
  const Roots part = roots_in(from_roots({1, 2, 3, 4}), 2.5, kInf);
  ASSERT_EQ(part.count, 2);
  EXPECT_NEAR(part.t[0], 3, 1e-12);
  EXPECT_EQ(roots_in(from_roots({1, 2, 3, 4}), 4.1, 9).count, 0);
}

TEST(Polynomial, DoubleAndCloseRoots) {
  const Roots d = roots_in(from_roots({1, 1, 3, -2}), -kInf, kInf);
  ASSERT_EQ(d.count, 3);
  EXPECT_NEAR(d.t[0], -2, 1e-12);
  EXPECT_NEAR(d.t[1], 1, 1e-7);
  EXPECT_NEAR(d.t[2], 3, 1e-12);
  // An irrational double root: rounding leaves the extremum a hair off zero.
  for (double x : {1.0 / 3, std::numbers::pi / 7, std::sqrt(0.3)}) {
    const Roots t = roots_in(from_roots({x, x, 2, -1}), -5, 5);
    ASSERT_EQ(t.count, 3) << x;
    EXPECT_NEAR(t.t[1], x, 1e-7);
  }
  const Roots c = roots_in(from_roots({0.5, 0.5 + 1e-6, 2, 7}), 0, 10);
  ASSERT_EQ(c.count, 4);
  EXPECT_NEAR(c.t[0], 0.5, 1e-9);  // the rounded coefficients alone allow ~5e-10
  EXPECT_NEAR(c.t[1], 0.5 + 1e-6, 1e-9);
}

TEST(Polynomial, RandomQuartics) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int i = 0; i < 2000; ++i) {
    std::array<double, 4> x{u(rng), u(rng), u(rng), u(rng)};
    std::sort(x.begin(), x.end());
    Polynomial p = from_roots({x[0], x[1], x[2], x[3]});
    for (double& c : p.c) c *= 0.37;
    const Roots r = roots_in(p, -kInf, kInf);
    ASSERT_EQ(r.count, 4);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(r.t[k], x[k], 1e-7 * (1 + std::abs(x[k])));
  }
}

TEST(Polynomial, Quadratic) {
  const Roots r = solve_quadratic(1e-20, 1, -2);  // nearly linear: the small root survives
  ASSERT_GE(r.count, 1);
  EXPECT_TRUE(std::abs(r.t[0] - 2) < 1e-12 || std::abs(r.t[1] - 2) < 1e-12);
  EXPECT_EQ(solve_quadratic(1, 0, 1).count, 0);
  EXPECT_EQ(solve_quadratic(0, 2, -4).count, 1);
}

// --- analytic shapes ---
TEST(Sphere, KnownHitsAndRanges) {
  const Sphere s(v(0, 0, 0), 1);
  const Ray r = ray(v(0, 0, -5), v(0, 0, 1));
  EXPECT_DOUBLE_EQ(*s.intersect(r, {0, kInf}), 4);
  EXPECT_DOUBLE_EQ(*s.intersect(r, {4.5, kInf}), 6);
  EXPECT_FALSE(s.intersect(r, {0, 3.9}));
  EXPECT_FALSE(s.intersect(r, {6.1, kInf}));
  EXPECT_DOUBLE_EQ(*s.intersect(ray(v(0, 0, 0), v(1, 1, 1)), {0, kInf}), 1);
  // A distant origin keeps its accuracy (naive b^2 - c would lose ~16 digits).
  const double far = 1e8;
  EXPECT_NEAR(*s.intersect(ray(v(0.6, 0, -far), v(0, 0, 1)), {0, kInf}), far - 0.8, 1e-7);
  EXPECT_FALSE(s.intersect(ray(v(1.0001, 0, -5), v(0, 0, 1)), {0, kInf}));
  EXPECT_NEAR(s.normal(v(0, 0, -1))[2], -1, 1e-15);
}

TEST(Sphere, RandomRays) {
  const Sphere s(v(0.3, -0.2, 0.1), 1.3);
  random_rays(s, sphere_ref(v(0.3, -0.2, 0.1), 1.3), v(0.3, -0.2, 0.1), 1.3, 1);
}

TEST(Box, KnownHitsAndNormals) {
  const Box b(v(1, 1, 1), v(-1, -2, -3));  // corners in any order
  EXPECT_DOUBLE_EQ(*b.intersect(ray(v(-5, 0, 0), v(1, 0, 0)), {0, kInf}), 4);
  EXPECT_DOUBLE_EQ(*b.intersect(ray(v(-5, 0, 0), v(1, 0, 0)), {4.5, kInf}), 6);
  EXPECT_DOUBLE_EQ(*b.intersect(ray(v(0, 0, 0), v(0, 0, -1)), {0, kInf}), 3);
  EXPECT_FALSE(b.intersect(ray(v(-5, 1.5, 0), v(1, 0, 0)), {0, kInf}));
  EXPECT_FALSE(b.intersect(ray(v(-5, 0, 0), v(1, 0, 0)), {0, 3}));
  EXPECT_EQ(b.normal(v(1, 0.2, 0.3)), v(1, 0, 0));
  EXPECT_EQ(b.normal(v(0.2, -2, 0.3)), v(0, -1, 0));
  EXPECT_EQ(b.normal(v(0.2, 0.3, -3.0000001)), v(0, 0, -1));
}

TEST(Box, RandomRays) {
  const Box b(v(-1, -0.5, -0.7), v(1.2, 0.5, 0.9));
  random_rays(b, box_ref(v(-1, -0.5, -0.7), v(1.2, 0.5, 0.9)), v(0, 0, 0), 1.2, 2);
}

TEST(Plane, HitsSidesAndParallel) {
  const Plane p(v(0, 0, 1), v(0, 0, 2));
  EXPECT_DOUBLE_EQ(*p.intersect(ray(v(0, 0, 5), v(0, 0, -1)), {0, kInf}), 4);
  EXPECT_FALSE(p.intersect(ray(v(0, 0, 5), v(0, 0, -1)), {0, 3}));
  EXPECT_FALSE(p.intersect(ray(v(0, 0, 5), v(1, 0, 0)), {0, kInf}));
  EXPECT_TRUE(p.inside(v(3, 4, 0.5)));
  EXPECT_FALSE(p.inside(v(3, 4, 1.5)));
  EXPECT_EQ(p.normal(v(0, 0, 1)), v(0, 0, 1));
  const Plane tilted(v(0.1, 0.2, 0.3), v(1, -2, 0.5));
  const Vec3 n = normalize(v(1, -2, 0.5));
  random_rays(tilted, {[=](const Vec3& q) { return dot(q - v(0.1, 0.2, 0.3), n); }}, v(0, 0, 0), 1, 3, 100);
}

TEST(Cylinder, KnownHits) {
  const Cylinder c(v(0, 0, 0), v(0, 0, 3), 1, 4);  // axis normalised, caps at z = +-2
  EXPECT_DOUBLE_EQ(*c.intersect(ray(v(-5, 0, 0), v(1, 0, 0)), {0, kInf}), 4);
  EXPECT_DOUBLE_EQ(*c.intersect(ray(v(0.5, 0, 7), v(0, 0, -1)), {0, kInf}), 5);   // top cap
  EXPECT_DOUBLE_EQ(*c.intersect(ray(v(0.5, 0, 7), v(0, 0, -1)), {6, kInf}), 9);   // bottom cap
  EXPECT_FALSE(c.intersect(ray(v(-5, 0, 2.5), v(1, 0, 0)), {0, kInf}));           // above the cap
  EXPECT_FALSE(c.intersect(ray(v(1.5, 0, 7), v(0, 0, -1)), {0, kInf}));           // beside it
  EXPECT_EQ(c.normal(v(0.3, 0.2, 2)), v(0, 0, 1));
  EXPECT_NEAR(c.normal(v(0, -1, 0.5))[1], -1, 1e-15);
}

TEST(Cylinder, RandomRaysTilted) {
  const Vec3 axis = v(0.3, 1, -0.4);
  const Cylinder c(v(0.2, 0, 0.1), axis, 0.6, 1.8);
  random_rays(c, cylinder_ref(v(0.2, 0, 0.1), axis, 0.6, 1.8), v(0.2, 0, 0.1), 1.0, 4);
}

TEST(Torus, KnownHitsAndRanges) {
  const Torus t(v(0, 0, 0), v(0, 0, 1), 2, 0.5);
  const Ray r = ray(v(-5, 0, 0), v(1, 0, 0));  // crosses the tube at x = -2.5, -1.5, 1.5, 2.5
  EXPECT_NEAR(*t.intersect(r, {0, kInf}), 2.5, 1e-12);
  EXPECT_NEAR(*t.intersect(r, {3, kInf}), 3.5, 1e-12);
  EXPECT_NEAR(*t.intersect(r, {3.6, kInf}), 6.5, 1e-12);
  EXPECT_FALSE(t.intersect(r, {3.6, 6.4}));
  EXPECT_FALSE(t.intersect(ray(v(0, 0, 5), v(0, 0, -1)), {0, kInf}));  // through the hole
  EXPECT_NEAR(*t.intersect(ray(v(2, 0, 5), v(0, 0, -1)), {0, kInf}), 4.5, 1e-12);
  EXPECT_NEAR(*t.intersect(ray(v(-1e6, 0, 0), v(1, 0, 0)), {0, kInf}), 1e6 - 2.5, 1e-9);  // far origin
  // Grazing the top of the tube at depth delta: first hit at x = -(2 + sqrt(r^2 - z^2)).
  for (double delta : {1e-2, 1e-4, 1e-6, 1e-8}) {
    const double z = 0.5 - delta;
    const auto h = t.intersect(ray(v(-5, 0, z), v(1, 0, 0)), {0, kInf});
    ASSERT_TRUE(h) << delta;
    EXPECT_NEAR(*h, 3 - std::sqrt(0.25 - z * z), 1e-9) << delta;
  }
  EXPECT_FALSE(t.intersect(ray(v(-5, 0, 0.5 + 1e-6), v(1, 0, 0)), {0, kInf}));
}

TEST(Torus, GrazingRaysAnywhere) {
  // Lines tangent to the surface, pushed 1e-6 inside it, from a random surface
  // point: the ray must find a hit before reaching that point.
  const Vec3 c = v(0.1, -0.3, 0.2), axis = v(0.4, -0.2, 1);
  const Torus t(c, axis, 1.5, 0.4);
  const Reference ref = torus_ref(c, axis, 1.5, 0.4);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ang(0, 2 * std::numbers::pi);
  int tested = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec3 w = normalize(axis), e1 = normalize(cross(w, v(1, 0, 0))), e2 = cross(w, e1);
    const double th = ang(rng), ph = ang(rng);
    const Vec3 radial = e1 * std::cos(th) + e2 * std::sin(th);
    const Vec3 n = radial * std::cos(ph) + w * std::sin(ph);
    const Vec3 p = c + radial * 1.5 + n * 0.4;
    const Vec3 tangent = normalize(cross(n, v(std::cos(ph), std::sin(th), 0.3)));
    const Vec3 o = p - n * 1e-6 - tangent * 3;
    if (ref.f(o) <= 0) continue;  // origin inside: the first hit would be an exit
    ++tested;
    const auto h = t.intersect(Ray{o, tangent}, {0, kInf});
    ASSERT_TRUE(h) << i;
    EXPECT_LE(*h, 3 + 1e-9);
    EXPECT_TRUE(on_surface(ref, o + tangent * *h, 1e-9));
  }
  EXPECT_GT(tested, 200);
}

TEST(Torus, RandomRays) {
  const Vec3 c = v(0, 0.2, -0.1), axis = v(1, 0.5, 0.2);
  random_rays(Torus(c, axis, 1.0, 0.35), torus_ref(c, axis, 1.0, 0.35), c, 1.4, 6);
}

TEST(Quadric, KnownShapesAndClipping) {
  const Quadric unit({1, 1, 1, 0, 0, 0, 0, 0, 0, -1});
  EXPECT_NEAR(*unit.intersect(ray(v(0, 0, -5), v(0, 0, 1)), {0, kInf}), 4, 1e-12);
  EXPECT_NEAR(*unit.intersect(ray(v(0, 0, -5), v(0, 0, 1)), {4.5, kInf}), 6, 1e-12);
  const Quadric tube({1, 1, 0, 0, 0, 0, 0, 0, 0, -1});  // infinite cylinder x^2 + y^2 = 1
  EXPECT_FALSE(tube.intersect(ray(v(0, 0, -5), v(0, 0, 1)), {0, kInf}));  // degenerate: along the axis
  EXPECT_TRUE(tube.inside(v(0, 0.5, 100)));
  EXPECT_NEAR(*tube.intersect(ray(v(-5, 0, 3), v(1, 0, 0)), {0, kInf}), 4, 1e-12);
  const Quadric clipped({1, 1, 0, 0, 0, 0, 0, 0, 0, -1}, Bounds{v(-2, -2, -1), v(2, 2, 1)});
  EXPECT_FALSE(clipped.intersect(ray(v(-5, 0, 3), v(1, 0, 0)), {0, kInf}));
  EXPECT_NEAR(*clipped.intersect(ray(v(-5, 0, 0.5), v(1, 0, 0)), {0, kInf}), 4, 1e-12);
  EXPECT_FALSE(clipped.inside(v(0, 0, 3)));
  EXPECT_EQ(clipped.bounds().hi, v(2, 2, 1));
  EXPECT_TRUE(std::isinf(tube.bounds().hi[0]));
  const Quadric plane({0, 0, 0, 0, 0, 0, 0, 0, 2, -1});  // 2z - 1 = 0: linear only
  EXPECT_NEAR(*plane.intersect(ray(v(0, 0, -1), v(0, 0, 1)), {0, kInf}), 1.5, 1e-15);
  EXPECT_NEAR(plane.normal(v(0, 0, 0.5))[2], 1, 1e-15);
}

TEST(Quadric, RandomRays) {
  const std::array<double, 10> ellipsoid{0.25, 1, 4, 0, 0, 0, 0, 0, 0, -1};
  random_rays(Quadric(ellipsoid), quadric_ref(ellipsoid), v(0, 0, 0), 2, 7);
  const std::array<double, 10> hyperboloid{1, 1, -1, 0.3, 0.2, -0.1, 0.1, -0.2, 0.3, -0.5};
  random_rays(Quadric(hyperboloid), quadric_ref(hyperboloid), v(0, 0, 0), 1.5, 8);
}

// --- implicit surfaces ---
TEST(Metaballs, SingleBallIsASphere) {
  const Metaballs m({{v(0, 0, 0), 1}}, 0);
  EXPECT_NEAR(*m.intersect(ray(v(0, 0, -5), v(0, 0, 1)), {0, kInf}), 4, 1e-9);
  EXPECT_NEAR(*m.intersect(ray(v(0, 0, -5), v(0, 0, 1)), {4.5, kInf}), 6, 1e-9);
  EXPECT_FALSE(m.intersect(ray(v(0, 0, -5), v(0, 0, 1)), {0, 3.9}));
  EXPECT_FALSE(m.intersect(ray(v(0, 1.001, -5), v(0, 0, 1)), {0, kInf}));
  EXPECT_NEAR(*m.intersect(ray(v(0, 0.999, -5), v(0, 0, 1)), {0, kInf}), 5 - std::sqrt(1 - 0.998001), 1e-9);
}

TEST(Metaballs, BlendAndRandomRays) {
  const std::vector<Metaballs::Ball> balls{{v(0, 0, 0), 0.6}, {v(0.9, 0.1, 0), 0.5}, {v(0.2, 0.8, 0.3), 0.4}};
  for (double k : {0.0, 0.3, 0.8}) {
    const Metaballs m(balls, k);
    const Reference ref = metaballs_ref(balls, k);
    // The smooth union bulges between the balls: the midpoint surface moves out.
    const auto h = m.intersect(ray(v(0.45, 0.05, -3), v(0, 0, 1)), {0, kInf});
    const auto h_ref = march(ref, ray(v(0.45, 0.05, -3), v(0, 0, 1)), {0, 6}, 1e-3);
    ASSERT_TRUE(h && h_ref);
    EXPECT_NEAR(*h, *h_ref, 1e-9);
    random_rays(m, ref, v(0.35, 0.3, 0.1), 1.3, 9 + static_cast<unsigned>(k * 10), 200);
  }
}

TEST(SphereTracer, GenericDistanceAndRange) {
  auto slab = [](const Vec3& p) { return std::abs(p[2]) - 0.5; };  // slab |z| < 0.5
  const Ray r = ray(v(0, 0, -3), v(0, 0.2, 1));
  const double s = 2.5 * length(v(0, 0.2, 1));
  EXPECT_NEAR(*sphere_trace(slab, r, {0, 10}), s, 1e-9);
  EXPECT_NEAR(*sphere_trace(slab, r, {s + 0.1, 10}), s * 3.5 / 2.5, 1e-9);
  EXPECT_FALSE(sphere_trace(slab, r, {0, s - 1e-3}));
  // A distance that never reaches zero must still end (max_steps / min_step).
  EXPECT_FALSE(sphere_trace([](const Vec3&) { return 1e-12; }, r, {0, 1e9}));
}

// --- CSG ---
TEST(Csg, KnownHits) {
  auto unit = [] { return std::make_unique<Sphere>(v(0, 0, 0), 1); };
  const Csg lens(CsgOp::Intersection, unit(), std::make_unique<Sphere>(v(1.5, 0, 0), 1));
  const Ray rx = ray(v(-5, 0, 0), v(1, 0, 0));
  EXPECT_NEAR(*lens.intersect(rx, {0, kInf}), 5.5, 1e-12);
  EXPECT_NEAR(lens.normal(rx.at(5.5))[0], -1, 1e-12);  // on the second sphere
  const Csg bite(CsgOp::Difference, unit(), std::make_unique<Sphere>(v(-1, 0, 0), 0.5));
  EXPECT_NEAR(*bite.intersect(rx, {0, kInf}), 4.5, 1e-12);
  EXPECT_NEAR(bite.normal(rx.at(4.5))[0], -1, 1e-12);  // the bitten sphere's normal, flipped
  const Csg both(CsgOp::Union, unit(), std::make_unique<Sphere>(v(1.5, 0, 0), 1));
  EXPECT_NEAR(*both.intersect(rx, {4.5, kInf}), 7.5, 1e-12);  // the inner surfaces are skipped
  EXPECT_FALSE(both.intersect(rx, {7.6, kInf}));
  EXPECT_TRUE(both.inside(v(1.2, 0, 0)));
  EXPECT_FALSE(lens.inside(v(-0.5, 0, 0)));
}

ShapePtr sp(Vec3 c, double r) { return std::make_unique<Sphere>(c, r); }
TEST(Csg, RandomRaysAgainstMembership) {
  const Vec3 o = v(0, 0, 0);
  {
    const Csg s(CsgOp::Union, sp(o, 1), sp(v(0.8, 0.2, 0), 0.7));
    random_rays(s, op_ref(CsgOp::Union, sphere_ref(o, 1), sphere_ref(v(0.8, 0.2, 0), 0.7)), o, 1.4, 10);
  }
  {
    const Csg s(CsgOp::Intersection, sp(o, 1.2), std::make_unique<Box>(v(-1, -1, -1), v(1, 1, 1)));
    random_rays(s, op_ref(CsgOp::Intersection, sphere_ref(o, 1.2), box_ref(v(-1, -1, -1), v(1, 1, 1))), o, 1.2, 11);
  }
  {
    const Csg s(CsgOp::Difference, std::make_unique<Box>(v(-1, -1, -1), v(1, 1, 1)), sp(o, 1.25));
    random_rays(s, op_ref(CsgOp::Difference, box_ref(v(-1, -1, -1), v(1, 1, 1)), sphere_ref(o, 1.25)), o, 1.2, 12);
  }
  {
    // ((sphere u cylinder) - torus) n half-space: nesting, an analytic quartic and an open child.
    const Vec3 ax = v(1, 0.2, 0);
    auto inner = std::make_unique<Csg>(CsgOp::Union, sp(o, 0.9), std::make_unique<Cylinder>(o, ax, 0.4, 2.6));
    auto cut = std::make_unique<Csg>(CsgOp::Difference, std::move(inner), std::make_unique<Torus>(o, v(0, 0, 1), 0.9, 0.25));
    const Csg s(CsgOp::Intersection, std::move(cut), std::make_unique<Plane>(v(0, 0, 0.3), v(0.1, 0.2, 1)));
    const Vec3 pn = normalize(v(0.1, 0.2, 1));
    const Reference plane{[=](const Vec3& p) { return dot(p - v(0, 0, 0.3), pn); }};
    const Reference ref = op_ref(CsgOp::Intersection,
                                 op_ref(CsgOp::Difference, op_ref(CsgOp::Union, sphere_ref(o, 0.9), cylinder_ref(o, ax, 0.4, 2.6)),
                                        torus_ref(o, v(0, 0, 1), 0.9, 0.25)),
                                 plane);
    random_rays(s, ref, o, 1.4, 13);
  }
  {
    // A sphere-traced child: restarting past its hits must not return them again.
    const std::vector<Metaballs::Ball> balls{{v(0, 0, 0.8), 0.5}, {v(0.5, 0, 0.9), 0.4}};
    const Csg s(CsgOp::Difference, std::make_unique<Box>(v(-1, -1, -1), v(1, 1, 1)), std::make_unique<Metaballs>(balls, 0.3));
    random_rays(s, op_ref(CsgOp::Difference, box_ref(v(-1, -1, -1), v(1, 1, 1)), metaballs_ref(balls, 0.3)), o, 1.2, 14, 200);
  }
}

TEST(Csg, BoundsCompose) {
  const Csg i(CsgOp::Intersection, sp(v(0, 0, 0), 1), sp(v(1.5, 0, 0), 1));
  EXPECT_EQ(i.bounds().lo, v(0.5, -1, -1));
  EXPECT_EQ(i.bounds().hi, v(1, 1, 1));
  const Csg d(CsgOp::Difference, sp(v(0, 0, 0), 1), sp(v(1.5, 0, 0), 1));
  EXPECT_EQ(d.bounds().hi, v(1, 1, 1));
  const Csg none(CsgOp::Intersection, sp(v(0, 0, 0), 1), sp(v(5, 0, 0), 1));
  EXPECT_TRUE(none.bounds().is_empty());
  EXPECT_FALSE(none.intersect(ray(v(-5, 0, 0), v(1, 0, 0)), {0, kInf}));
}

}  // namespace
}  // namespace deflect
