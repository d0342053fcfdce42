#pragma once
// A ray deflector <C, G, R> (Kurzion & Yagel 1995): inside the ball |p - C| <= R
// it moves p by G * (1 - r^2/R^2)^2, elsewhere it is the identity.
// Written once for any dimension: 3-D renders and 2-D image warps share it.
#include <cmath>
#include <optional>

#include "core/ray.h"
#include "core/interval.h"
#include "core/vec.h"

namespace deflect {

// |G| / R must stay below this for T to be one-to-one (docs/deflectors.md).
inline constexpr double kFoldoverBound = 0.649519052838329;  // 3 sqrt(3) / 8

// Tight bounds on derivatives of one deflector, per unit |G|/R (and per 1/R):
// |DT| <= 1 + kJacobianSlope |G|/R, |D^2 T| <= kHessianBound |G|/R^2.
inline constexpr double kJacobianSlope = 1.5396007178390020;  // 8 / (3 sqrt 3)
inline constexpr double kHessianBound = 8.0;

template <std::size_t N>
struct DeflectorN {
  Vec<N> center;
  Vec<N> gravity;
  double radius = 1.0;

  double strength() const { return length(gravity) / radius; }  // |G| / R
  bool folds_over() const { return strength() >= kFoldoverBound; }
  // How far from the centre T can carry a point of the ball. Up to
  // |G| = 27/32 R, T maps the ball into itself (on the axis of G, the point at
  // R/3 ahead of the centre goes furthest: x + |G| (1 - x^2/R^2)^2 <= R exactly
  // then); stronger fields, allowed only past the foldover bound, can push a
  // point out by up to |G|.
  double image_radius() const {
    return length(gravity) <= 27.0 / 32.0 * radius ? radius : radius + length(gravity);
  }
  bool contains(const Vec<N>& p) const {
    return length_squared(p - center) <= radius * radius;
  }

  // S(p) = (1 - r^2/R^2)^2 inside the ball, 0 outside.
  double falloff(const Vec<N>& p) const {
    const double w = 1.0 - length_squared(p - center) / (radius * radius);
    return w > 0 ? w * w : 0.0;
  }

  Vec<N> transform(const Vec<N>& p) const { return p + gravity * falloff(p); }

  // J = I + G (grad S)^T with grad S = -4 (1 - r^2/R^2) (p - C) / R^2.
  Mat<N> jacobian(const Vec<N>& p) const {
    Mat<N> j = Mat<N>::identity();
    const Vec<N> d = p - center;
    const double inv_r2 = 1.0 / (radius * radius);
    const double w = 1.0 - length_squared(d) * inv_r2;
    if (w <= 0) return j;
    const double k = -4.0 * w * inv_r2;
    for (std::size_t r = 0; r < N; ++r)
      for (std::size_t c = 0; c < N; ++c) j(r, c) += gravity[r] * k * d[c];
    return j;
  }

  // T moves points only along G, so T^-1(q) = q - s G with s = S(q - s G), s in [0, 1].
  // g(s) = s - S(q - s G) is increasing under the foldover bound; Newton steps are
  // kept inside a shrinking bracket so the iteration cannot escape.
  Vec<N> inverse(const Vec<N>& q) const {
    const double g2 = length_squared(gravity);
    if (g2 == 0.0) return q;
    // Points reached by T lie in the ball; outside it T is the identity.
    if (!contains(q)) return q;
    double lo = 0.0, hi = 1.0, s = falloff(q);
    const double inv_r2 = 1.0 / (radius * radius);
    for (int it = 0; it < 100; ++it) {
      const Vec<N> p = q - gravity * s;
      const Vec<N> d = p - center;
      const double w = 1.0 - length_squared(d) * inv_r2;
      const double S = w > 0 ? w * w : 0.0;
      const double g = s - S;
      if (g == 0.0) break;
      (g < 0 ? lo : hi) = s;
      // dg/ds = 1 - d/ds S(q - s G) = 1 + grad S . G = 1 - 4 w (d . G) / R^2
      const double dg = w > 0 ? 1.0 - 4.0 * w * inv_r2 * dot(d, gravity) : 1.0;
      double next = s - g / dg;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (std::abs(next - s) <= 1e-17 || hi - lo <= 1e-16) {
        s = next;
        break;
      }
      s = next;
    }
    return q - gravity * s;
  }

  // Parameter range where the ray lies inside the ball, if any.
  std::optional<Interval> ray_overlap(const RayN<N>& ray) const {
    const Vec<N> oc = ray.origin - center;
    const double a = length_squared(ray.direction);
    const double b = dot(oc, ray.direction);
    const double c = length_squared(oc) - radius * radius;
    if (a == 0) return std::nullopt;
    // b^2 - a c, without its cancellation: a (R^2 - |oc_perp|^2), from the
    // part of oc across the ray. A ball 1e-8 across seen from 5 away had
    // R^2 lost against |oc|^2 and was never entered.
    const Vec<N> across = oc - ray.direction * (b / a);
    const double disc = a * (radius * radius - length_squared(across));
    if (disc <= 0) return std::nullopt;
    const double sq = std::sqrt(disc);
    // Numerically stable roots.
    const double q = b >= 0 ? -(b + sq) : -(b - sq);
    double t0 = q / a, t1 = c / q;
    if (t0 > t1) std::swap(t0, t1);
    return Interval{t0, t1};
  }
};

using Deflector = DeflectorN<3>;
using Deflector2 = DeflectorN<2>;

}  // namespace deflect
