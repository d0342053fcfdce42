#include "volume/transfer_table.h"

#include <algorithm>
#include <cmath>

namespace deflect {

namespace {

// The shortest distance between two successive points of distinct values.
template <typename Points>
double shortest_segment(const Points& points, double shortest) {
  for (std::size_t k = 1; k < points.size(); ++k)
    if (const double gap = points[k].value - points[k - 1].value; gap > 0) shortest = std::min(shortest, gap);
  return shortest;
}

}  // namespace

TransferTable::TransferTable(const TransferFunction& tf, double step) {
  double lo = tf.lowest(), hi = tf.highest();
  if (!(hi > lo)) hi = lo + 1.0;  // a constant function: any span will do
  const double segment = shortest_segment(tf.opacity_points(), shortest_segment(tf.color_points(), hi - lo));
  const double wanted = std::ceil((hi - lo) / segment * kPerSegment);
  // Points spanning past the double range make `wanted` NaN: the small table then.
  int size = wanted >= kMaxSize ? kMaxSize : wanted >= kMinSize ? static_cast<int>(wanted) : kMinSize;
  double start = lo, spacing = (hi - lo) / (size - 1);
  // The spacing rounded down to a power of two, entries at its multiples:
  // points at such values then fall on entries (between them the linear
  // interpolation is exact, and across one it smooths a kink over a spacing;
  // a 1-wide ramp over 0..65535 came out 0.08 off at nearest entries). Where
  // that needs more than kMaxSize entries, twice the power.
  if (std::isfinite(spacing) && spacing > 0) {
    for (double p = std::exp2(std::floor(std::log2(spacing))); std::isfinite(p); p *= 2) {
      const double s = std::floor(lo / p) * p, count = std::ceil((hi - s) / p) + 1;
      if (count <= kMaxSize) {
        start = s, spacing = p, size = static_cast<int>(count);
        break;
      }
    }
  }
  blends_ = !(segment / spacing >= kPerSegment);
  entries_.assign(static_cast<std::size_t>(size) + 1, Entry{});
  depth_.assign(static_cast<std::size_t>(size) + 1, 0.0f);
  opaque_before_.assign(static_cast<std::size_t>(size) + 2, 0);
  lo_ = static_cast<float>(start);
  last_ = static_cast<float>(size - 1);
  scale_ = static_cast<float>(1.0 / spacing);
  // Capped just below 1 so the optical depth stays finite (27.6 a voxel). A
  // step of half a voxel then still stops all but 1e-6 of the light, as a
  // fully opaque voxel should (1 - 1e-6 let 0.1% through: alpha 0.999).
  constexpr double kMaxAlpha = 1.0 - 1e-12;
  for (int i = 0; i <= size; ++i) {
    const double v = start + spacing * std::min(i, size - 1);  // the extra entry repeats the last
    const Vec3 c = tf.color(v);
    const double a = std::min(tf.opacity(v), kMaxAlpha);
    const double depth = -std::log1p(-a) * step;
    Entry& e = entries_[static_cast<std::size_t>(i)];
    e.r = static_cast<float>(c[0]), e.g = static_cast<float>(c[1]), e.b = static_cast<float>(c[2]);
    e.alpha = static_cast<float>(-std::expm1(-depth));
    depth_[static_cast<std::size_t>(i)] = static_cast<float>(depth);
    opaque_before_[static_cast<std::size_t>(i) + 1] = opaque_before_[static_cast<std::size_t>(i)] + (e.alpha > 0);
  }
}

}  // namespace deflect
