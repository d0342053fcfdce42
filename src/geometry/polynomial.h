#pragma once
// Real roots of small polynomials, for analytic ray-surface hits (torus quartic,
// quadric quadratics). Closed-form quartic formulas lose half the digits near the
// double roots that grazing rays produce, so roots are instead isolated between
// the critical points (roots of the derivative, found the same way recursively),
// where the polynomial is monotone, and refined by safeguarded Newton steps.
// A sign change inside a monotone piece cannot be missed, so neither can a hit
// that really penetrates the surface; exact tangencies are caught by testing
// the extrema against the rounding error of evaluation.
#include <array>
#include <cstddef>

namespace deflect {

inline constexpr int kMaxPolynomialDegree = 6;

// Coefficients in ascending order: c[0] + c[1] x + ... + c[degree] x^degree.
struct Polynomial {
  std::array<double, kMaxPolynomialDegree + 1> c{};
  int degree = 0;

  double operator()(double x) const;
  Polynomial derivative() const;
  // Bound on the rounding error of operator()(x) (Horner, a few ulps per term).
  double rounding_error(double x) const;
};

struct Roots {
  std::array<double, kMaxPolynomialDegree> t{};
  int count = 0;

  void push(double x) { t[static_cast<std::size_t>(count++)] = x; }
  const double* begin() const { return t.data(); }
  const double* end() const { return t.data() + count; }
};

// Real roots of a x^2 + b x + c, ascending; handles a == 0 (linear). Uses the
// cancellation-free form and an fma-corrected discriminant.
Roots solve_quadratic(double a, double b, double c);

// All real roots of p in [lo, hi], ascending, each listed once (a double root once).
// Infinite ends are replaced by the Cauchy root bound.
Roots roots_in(const Polynomial& p, double lo, double hi);

}  // namespace deflect
