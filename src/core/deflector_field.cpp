#include "core/deflector_field.h"

#include <algorithm>
#include <string>

namespace deflect {

template <std::size_t N>
DeflectorFieldN<N>::DeflectorFieldN(std::vector<DeflectorN<N>> deflectors, std::size_t max_overlaps)
    : deflectors_(std::move(deflectors)),
      later_(deflectors_.size()),
      earlier_(deflectors_.size()) {
  std::vector<typename BallBVH<N>::Ball> balls;
  balls.reserve(deflectors_.size());
  for (const auto& d : deflectors_) balls.push_back({d.center, d.radius});
  std::vector<typename BallGrid<N>::Ball> grid_balls;
  grid_balls.reserve(deflectors_.size());
  for (const auto& d : deflectors_) grid_balls.push_back({d.center, d.radius});
  grid_ = BallGrid<N>(grid_balls);
  bvh_ = BallBVH<N>(std::move(balls));

  // Overlap lists through the BVH: each field's box finds its candidates. A
  // later field must meet where field i can leave its points: its ball, or
  // more for a field past 27/32 (image_radius), else T_all would skip it.
  std::size_t pairs = 0;
  for (std::uint32_t i = 0; i < deflectors_.size(); ++i) {
    const auto& a = deflectors_[i];
    const double out = a.image_radius();
    bvh_.for_each_overlapping_box(a.center - splat<N>(out), a.center + splat<N>(out),
                                  [&](std::uint32_t j) {
                                    if (j <= i) return;
                                    const auto& b = deflectors_[j];
                                    const double reach = out + b.radius;
                                    if (length_squared(a.center - b.center) <= reach * reach) {
                                      later_[i].push_back(j);
                                      earlier_[j].push_back(i);
                                      ++pairs;
                                    }
                                  });
    if (pairs > max_overlaps)
      throw TooManyOverlaps("the deflectors' fields overlap in more than " + std::to_string(max_overlaps) +
                            " pairs (fields piled on one another; merge them into fewer, stronger ones)");
  }
  for (auto& l : later_) std::sort(l.begin(), l.end());
  for (auto& e : earlier_) std::sort(e.begin(), e.end(), std::greater<>());
}

template <std::size_t N>
std::uint32_t DeflectorFieldN<N>::primary(const Vec<N>& p) const {
  std::uint32_t best = kNone;
  if (grid_.usable()) {
    grid_.for_each_candidate(p, [&](std::uint32_t i) {
      if (i < best && deflectors_[i].contains(p)) best = i;
    });
    return best;
  }
  bvh_.for_each_containing(p, [&](std::uint32_t i) { best = std::min(best, i); });
  return best;
}

template <std::size_t N>
std::uint32_t DeflectorFieldN<N>::last_containing(const Vec<N>& p) const {
  std::uint32_t best = kNone;
  const auto keep_largest = [&](std::uint32_t i) {
    if ((best == kNone || i > best) && deflectors_[i].contains(p)) best = i;
  };
  if (grid_.usable()) {
    grid_.for_each_candidate(p, keep_largest);
    return best;
  }
  bvh_.for_each_containing(p, keep_largest);
  return best;
}

template <std::size_t N>
Vec<N> DeflectorFieldN<N>::transform(const Vec<N>& p) const {
  return walk(p, [](std::uint32_t, const Vec<N>&) {});
}

template <std::size_t N>
Vec<N> DeflectorFieldN<N>::transform(const Vec<N>& p, Mat<N>& jacobian) const {
  jacobian = Mat<N>::identity();
  return walk(p, [&](std::uint32_t i, const Vec<N>& at) {
    jacobian = deflectors_[i].jacobian(at) * jacobian;
  });
}

template <std::size_t N>
Mat<N> DeflectorFieldN<N>::jacobian(const Vec<N>& p) const {
  Mat<N> j;
  transform(p, j);
  return j;
}

// T_all^-1 = T_0^-1 o ... o T_n^-1: undo the last deflector first. T_i^-1 maps
// ball i into itself, so after it only earlier deflectors meeting field i apply.
template <std::size_t N>
Vec<N> DeflectorFieldN<N>::inverse(const Vec<N>& q) const {
  Vec<N> p = q;
  std::uint32_t i = last_containing(p);
  while (i != kNone) {
    p = deflectors_[i].inverse(p);
    std::uint32_t next = kNone;
    for (std::uint32_t j : earlier_[i])
      if (deflectors_[j].contains(p)) {
        next = j;
        break;
      }
    i = next;
  }
  return p;
}

template class DeflectorFieldN<2>;
template class DeflectorFieldN<3>;

}  // namespace deflect
