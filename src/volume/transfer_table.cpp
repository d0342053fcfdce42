#include "volume/transfer_table.h"

#include <algorithm>
#include <cmath>

namespace deflect {

TransferTable::TransferTable(const TransferFunction& tf, double step) {
  double lo = tf.lowest(), hi = tf.highest();
  if (!(hi > lo)) hi = lo + 1.0;  // a constant function: any span will do
  lo_ = static_cast<float>(lo);
  scale_ = static_cast<float>((kSize - 1) / (hi - lo));
  // Capped just below 1 so the optical depth stays finite; 1 - 1e-6 is opaque to 8 bits.
  constexpr double kMaxAlpha = 1.0 - 1e-6;
  for (int i = 0; i < kSize; ++i) {
    const double v = lo + (hi - lo) * i / (kSize - 1);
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
