#pragma once
// Sphere tracing (Hart 1996) for any distance bound f with |grad f| <= lipschitz:
// no surface lies within |f(p)| / lipschitz of p, so stepping that far is safe,
// whichever side p is on. A hit is reported only where f changes sign (then
// bisected), so sphere-traced shapes agree with their own inside(); rays that
// merely brush the surface without crossing it are misses.
#include <algorithm>
#include <cmath>
#include <optional>

#include "core/interval.h"
#include "core/ray.h"

namespace deflect {

struct SphereTraceOptions {
  double lipschitz = 1.0;    // bound on |grad f| along the ray
  double min_step = 1e-6;    // progress per step near the surface, so grazing rays end
  double tolerance = 1e-10;  // width of the final bracket around the root
  int max_steps = 100000;    // last resort against pathological distance functions
};

// First t in `range` where f(ray.at(t)) changes sign (or is exactly zero).
// `range` should be finite (clip it to the shape's bounds first).
template <class Distance>
std::optional<double> sphere_trace(const Distance& f, const Ray& ray, Interval range,
                                   const SphereTraceOptions& options = {}) {
  if (range.empty() || !std::isfinite(range.lo)) return std::nullopt;
  double t = range.lo;
  double ft = f(ray.at(t));
  if (ft == 0.0) return t;
  for (int step = 0; step < options.max_steps && t < range.hi; ++step) {
    const double advance = std::max(std::abs(ft) / options.lipschitz, options.min_step);
    const double tn = std::min(t + advance, range.hi);
    if (!(tn > t)) return std::nullopt;  // t so large that the step vanished in rounding
    const double fn = f(ray.at(tn));
    if (fn == 0.0) return tn;
    if ((fn < 0.0) != (ft < 0.0)) {
      // Bisection rather than secant steps: blended distances are only piecewise
      // smooth, and the bracket is at most a few min_steps wide anyway.
      double a = t, b = tn;
      const bool a_negative = ft < 0.0;
      for (int i = 0; i < 200 && b - a > options.tolerance; ++i) {
        const double m = 0.5 * (a + b);
        if (!(m > a && m < b)) break;  // bracket can no longer shrink
        const double fm = f(ray.at(m));
        if (fm == 0.0) return m;
        if ((fm < 0.0) == a_negative) {
          a = m;
        } else {
          b = m;
        }
      }
      return 0.5 * (a + b);
    }
    if (!std::isfinite(fn)) return std::nullopt;
    t = tn;
    ft = fn;
  }
  return std::nullopt;
}

}  // namespace deflect
