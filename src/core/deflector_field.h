#pragma once
// An ordered set of deflectors acting in index order: T_all = T_n o ... o T_0.
// Because T_i maps its ball into itself (up to |G| = 27/32 R; a stronger field
// reaches |G| further, see DeflectorN::image_radius), after T_i only later
// deflectors whose fields meet that reach can move a point again; each
// deflector keeps that list (and the mirror list of earlier ones, for the inverse).
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/ball_bvh.h"
#include "core/ball_grid.h"
#include "core/deflector.h"

namespace deflect {

// Thrown when the fields overlap in more pairs than a field keeps: the lists
// grow with the square of how many fields meet (20,000 fields on one spot took
// 1.9 GB), and a point in such a pile is moved by all of them anyway.
struct TooManyOverlaps : std::length_error {
  using std::length_error::length_error;
};

template <std::size_t N>
class DeflectorFieldN {
 public:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  // 20 million pairs: 160 MB of lists. A million scattered fields meeting ten
  // others each stay well within it.
  static constexpr std::size_t kMaxOverlaps = 20'000'000;

  DeflectorFieldN() = default;
  // Throws TooManyOverlaps past max_overlaps overlapping pairs.
  explicit DeflectorFieldN(std::vector<DeflectorN<N>> deflectors, std::size_t max_overlaps = kMaxOverlaps);

  const std::vector<DeflectorN<N>>& deflectors() const { return deflectors_; }
  std::size_t size() const { return deflectors_.size(); }
  bool empty() const { return deflectors_.empty(); }
  const BallBVH<N>& bvh() const { return bvh_; }

  // Later deflectors j > i whose fields meet field i, ascending.
  const std::vector<std::uint32_t>& later_overlaps(std::uint32_t i) const { return later_[i]; }
  // Earlier deflectors j < i whose fields meet field i, descending.
  const std::vector<std::uint32_t>& earlier_overlaps(std::uint32_t i) const { return earlier_[i]; }

  // Smallest index whose field holds p, or kNone.
  std::uint32_t primary(const Vec<N>& p) const;
  // Largest index whose field holds p, or kNone.
  std::uint32_t last_containing(const Vec<N>& p) const;

  Vec<N> transform(const Vec<N>& p) const;
  Vec<N> inverse(const Vec<N>& q) const;
  // Jacobian of T_all at p: the product of the Jacobians along the chain of points.
  Mat<N> jacobian(const Vec<N>& p) const;
  // T_all(p) and its Jacobian in one pass.
  Vec<N> transform(const Vec<N>& p, Mat<N>& jacobian) const;

  // Calls visit(i, p_before) for each deflector that acts on p, in order; returns T_all(p).
  template <typename Visit>
  Vec<N> walk(Vec<N> p, Visit&& visit) const {
    std::uint32_t i = primary(p);
    while (i != kNone) {
      visit(i, p);
      p = deflectors_[i].transform(p);
      std::uint32_t next = kNone;
      for (std::uint32_t j : later_[i])
        if (deflectors_[j].contains(p)) {
          next = j;
          break;
        }
      i = next;
    }
    return p;
  }

 private:
  std::vector<DeflectorN<N>> deflectors_;
  std::vector<std::vector<std::uint32_t>> later_, earlier_;
  BallBVH<N> bvh_;    // ray queries and overlap lists
  BallGrid<N> grid_;  // point queries, when the balls fit a grid
};

using DeflectorField = DeflectorFieldN<3>;
using DeflectorField2 = DeflectorFieldN<2>;

extern template class DeflectorFieldN<2>;
extern template class DeflectorFieldN<3>;

}  // namespace deflect
