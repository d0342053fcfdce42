#include "geometry/polynomial.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deflect {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Exact zero leading terms would make the root bound and the recursion divide by zero.
Polynomial trimmed(Polynomial p) {
  while (p.degree > 0 && p.c[static_cast<std::size_t>(p.degree)] == 0.0) --p.degree;
  return p;
}

bool is_zero(const Polynomial& p, double x, double fx) {
  return std::abs(fx) <= p.rounding_error(x);
}

// The one root of a monotone piece [a, b] with f(a), f(b) of opposite signs.
// Newton converges quadratically once close; the bracket keeps it from wandering
// off the piece, and bisection takes over whenever Newton would leave it.
double refine(const Polynomial& p, const Polynomial& dp, double a, double b, double fa) {
  double x = 0.5 * (a + b);
  for (int iter = 0; iter < 200; ++iter) {
    const double fx = p(x);
    if (fx == 0.0) return x;
    if ((fx < 0) == (fa < 0)) {
      a = x;
      fa = fx;
    } else {
      b = x;
    }
    const double d = dp(x);
    double next = d != 0.0 ? x - fx / d : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    if (std::abs(next - x) <= 4 * kEps * std::abs(x) || b - a <= 4 * kEps * std::max(std::abs(a), std::abs(b))) {
      return next;
    }
    x = next;
  }
  return x;
}

}  // namespace

double Polynomial::operator()(double x) const {
  double r = c[static_cast<std::size_t>(degree)];
  for (int k = degree - 1; k >= 0; --k) r = r * x + c[static_cast<std::size_t>(k)];
  return r;
}

Polynomial Polynomial::derivative() const {
  Polynomial d;
  d.degree = std::max(degree - 1, 0);
  for (int k = 1; k <= degree; ++k) d.c[static_cast<std::size_t>(k - 1)] = k * c[static_cast<std::size_t>(k)];
  return d;
}

double Polynomial::rounding_error(double x) const {
  double r = std::abs(c[static_cast<std::size_t>(degree)]);
  const double ax = std::abs(x);
  for (int k = degree - 1; k >= 0; --k) r = r * ax + std::abs(c[static_cast<std::size_t>(k)]);
  return 4.0 * (degree + 1) * kEps * r;
}

Roots solve_quadratic(double a, double b, double c) {
  Roots r;
  if (a == 0.0) {
    if (b != 0.0) r.push(-c / b);
    return r;
  }
  // Kahan: b^2 - 4ac with the rounding of both products recovered by fma, so that
  // nearly tangent rays keep their sign.
  const double bb = b * b, bb_err = std::fma(b, b, -bb);
  const double ac = 4.0 * a * c, ac_err = std::fma(4.0 * a, c, -ac);
  const double disc = (bb - ac) + (bb_err - ac_err);
  if (disc < 0.0) return r;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  if (q == 0.0) {  // b == 0 and c == 0: a double root at zero
    r.push(0.0);
    return r;
  }
  double x0 = q / a, x1 = c / q;
  if (x0 > x1) std::swap(x0, x1);
  r.push(x0);
  if (x1 != x0) r.push(x1);
  return r;
}

Roots roots_in(const Polynomial& poly, double lo, double hi) {
  const Polynomial p = trimmed(poly);
  Roots out;
  if (!(lo <= hi)) return out;
  if (p.degree == 0) return out;  // constant: no isolated roots (zero polynomial included)
  if (std::isinf(lo) || std::isinf(hi)) {
    double bound = 0;
    for (int k = 0; k < p.degree; ++k) {
      bound = std::max(bound, std::abs(p.c[static_cast<std::size_t>(k)] / p.c[static_cast<std::size_t>(p.degree)]));
    }
    bound = std::min(1.0 + bound, std::numeric_limits<double>::max() / 4);
    lo = std::max(lo, -bound);
    hi = std::min(hi, bound);
  }
  if (p.degree <= 2) {
    for (double x : solve_quadratic(p.degree == 2 ? p.c[2] : 0.0, p.c[1], p.c[0])) {
      if (x >= lo && x <= hi) out.push(x);
    }
    return out;
  }

  const Polynomial dp = p.derivative();
  std::array<double, kMaxPolynomialDegree + 1> knots{};
  int n = 0;
  knots[static_cast<std::size_t>(n++)] = lo;
  for (double x : roots_in(dp, lo, hi)) {
    if (x > knots[static_cast<std::size_t>(n - 1)] && x < hi) knots[static_cast<std::size_t>(n++)] = x;
  }
  knots[static_cast<std::size_t>(n++)] = hi;

  std::array<double, kMaxPolynomialDegree + 1> f{};
  std::array<bool, kMaxPolynomialDegree + 1> zero{};
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    f[k] = p(knots[k]);
    zero[k] = is_zero(p, knots[k], f[k]);
  }
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (zero[k]) {
      // A knot that is numerically a root is one (a tangency at an extremum);
      // its neighbouring pieces are monotone, so they hold no other root.
      if (out.count == 0 || out.t[static_cast<std::size_t>(out.count - 1)] != knots[k]) out.push(knots[k]);
      continue;
    }
    if (i + 1 < n && !zero[k + 1] && (f[k] < 0) != (f[k + 1] < 0)) {
      out.push(refine(p, dp, knots[k], knots[k + 1], f[k]));
    }
  }
  return out;
}

}  // namespace deflect
