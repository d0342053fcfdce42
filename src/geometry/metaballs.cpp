#include "geometry/metaballs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace deflect {

Metaballs::Metaballs(std::vector<Ball> balls, double smoothness)
    : balls_(std::move(balls)), k_(std::max(0.0, smoothness)) {
  for (auto& b : balls_) b.radius = std::abs(b.radius);
}

double Metaballs::evaluate(const Vec3& p, Vec3* grad) const {
  double d = std::numeric_limits<double>::infinity();
  Vec3 g;
  bool first = true;
  for (const Ball& ball : balls_) {
    const Vec3 rel = p - ball.center;
    const double l = length(rel);
    const double di = l - ball.radius;
    const Vec3 gi = l > 0.0 ? rel / l : Vec3{};
    if (first) {
      d = di;
      g = gi;
      first = false;
      continue;
    }
    // Weight h of the running union (iq's polynomial smin): 1 keeps d, 0 takes di.
    const double h = k_ > 0.0 ? std::clamp(0.5 + 0.5 * (di - d) / k_, 0.0, 1.0) : (d < di ? 1.0 : 0.0);
    // d/dd smin = h and d/ddi smin = 1 - h exactly (the k h (1-h) term's
    // derivative cancels the rest), so blending the gradients is exact.
    d = di + h * (d - di) - k_ * h * (1.0 - h);
    if (grad) g = g * h + gi * (1.0 - h);
  }
  if (grad) *grad = g;
  return d;
}

double Metaballs::distance(const Vec3& p) const { return evaluate(p, nullptr); }

Vec3 Metaballs::gradient(const Vec3& p) const {
  Vec3 g;
  evaluate(p, &g);
  return g;
}

Bounds Metaballs::bounds() const {
  // smin >= min - k/4, so growing each ball's box by k holds the whole blend.
  Bounds b;
  for (const Ball& ball : balls_) {
    const Vec3 ext = splat<3>(ball.radius + k_);
    b.extend(Bounds{ball.center - ext, ball.center + ext});
  }
  return b;
}

}  // namespace deflect
