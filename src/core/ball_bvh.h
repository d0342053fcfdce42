#pragma once
// A bounding volume hierarchy over balls (deflector fields), in any dimension.
// Point and ray queries visit only the balls they may touch, so a scene of
// 10,000 deflectors costs a ray little more than one of 10 when it meets few.
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "core/interval.h"
#include "core/ray.h"
#include "core/vec.h"

namespace deflect {

template <std::size_t N>
class BallBVH {
 public:
  struct Ball {
    Vec<N> center;
    double radius;
  };

  BallBVH() = default;
  explicit BallBVH(std::vector<Ball> balls) : balls_(std::move(balls)) {
    order_.resize(balls_.size());
    std::iota(order_.begin(), order_.end(), 0u);
    if (!balls_.empty()) build(0, static_cast<std::uint32_t>(balls_.size()));
  }

  // Calls visit(index) for every ball that contains p.
  template <typename Visit>
  void for_each_containing(const Vec<N>& p, Visit&& visit) const {
    if (nodes_.empty()) return;
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (!n.contains(p)) continue;
      if (n.count > 0) {
        for (std::uint32_t k = n.first; k < n.first + n.count; ++k) {
          const Ball& b = balls_[order_[k]];
          if (length_squared(p - b.center) <= b.radius * b.radius) visit(order_[k]);
        }
      } else {
        stack[top++] = n.first;
        stack[top++] = n.first + 1;
      }
    }
  }

  // Calls visit(index) for every ball whose box the ray meets within `range`.
  // The caller does the exact ray-ball test.
  template <typename Visit>
  void for_each_along(const RayN<N>& ray, Interval range, Visit&& visit) const {
    if (nodes_.empty()) return;
    Vec<N> inv;
    for (std::size_t i = 0; i < N; ++i) inv[i] = 1.0 / ray.direction[i];
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (!n.hit(ray, inv, range)) continue;
      if (n.count > 0) {
        for (std::uint32_t k = n.first; k < n.first + n.count; ++k) visit(order_[k]);
      } else {
        stack[top++] = n.first;
        stack[top++] = n.first + 1;
      }
    }
  }

  // Calls visit(index) for every ball whose box overlaps the box [lo, hi].
  template <typename Visit>
  void for_each_overlapping_box(const Vec<N>& lo, const Vec<N>& hi, Visit&& visit) const {
    if (nodes_.empty()) return;
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      bool overlap = true;
      for (std::size_t i = 0; i < N; ++i) overlap = overlap && n.lo[i] <= hi[i] && lo[i] <= n.hi[i];
      if (!overlap) continue;
      if (n.count > 0) {
        for (std::uint32_t k = n.first; k < n.first + n.count; ++k) visit(order_[k]);
      } else {
        stack[top++] = n.first;
        stack[top++] = n.first + 1;
      }
    }
  }

 private:
  struct Node {
    Vec<N> lo, hi;
    std::uint32_t first = 0;  // first child (inner) or first ordered ball (leaf)
    std::uint32_t count = 0;  // 0 for inner nodes

    bool contains(const Vec<N>& p) const {
      for (std::size_t i = 0; i < N; ++i)
        if (p[i] < lo[i] || p[i] > hi[i]) return false;
      return true;
    }
    bool hit(const RayN<N>& ray, const Vec<N>& inv, Interval range) const {
      double t0 = range.lo, t1 = range.hi;
      for (std::size_t i = 0; i < N; ++i) {
        double a = (lo[i] - ray.origin[i]) * inv[i];
        double b = (hi[i] - ray.origin[i]) * inv[i];
        if (a > b) std::swap(a, b);
        // NaN (0 * inf) means the ray lies in the slab's plane: treat as inside.
        if (a == a) t0 = std::max(t0, a);
        if (b == b) t1 = std::min(t1, b);
      }
      return t0 <= t1;
    }
  };

  static constexpr std::uint32_t kLeafSize = 4;

  // Median split on the widest axis of the centres; depth stays near log2(n).
  void build(std::uint32_t begin, std::uint32_t end) {
    struct Task {
      std::uint32_t node, begin, end;
    };
    nodes_.reserve(2 * balls_.size() / kLeafSize + 2);
    nodes_.push_back({});
    std::vector<Task> tasks{{0, begin, end}};
    while (!tasks.empty()) {
      const Task t = tasks.back();
      tasks.pop_back();
      Vec<N> lo = splat<N>(1e300), hi = splat<N>(-1e300), clo = lo, chi = hi;
      for (std::uint32_t k = t.begin; k < t.end; ++k) {
        const Ball& b = balls_[order_[k]];
        lo = min(lo, b.center - splat<N>(b.radius));
        hi = max(hi, b.center + splat<N>(b.radius));
        clo = min(clo, b.center);
        chi = max(chi, b.center);
      }
      nodes_[t.node].lo = lo;
      nodes_[t.node].hi = hi;
      if (t.end - t.begin <= kLeafSize) {
        nodes_[t.node].first = t.begin;
        nodes_[t.node].count = t.end - t.begin;
        continue;
      }
      std::size_t axis = 0;
      for (std::size_t i = 1; i < N; ++i)
        if (chi[i] - clo[i] > chi[axis] - clo[axis]) axis = i;
      const std::uint32_t mid = t.begin + (t.end - t.begin) / 2;
      std::nth_element(order_.begin() + t.begin, order_.begin() + mid, order_.begin() + t.end,
                       [&](std::uint32_t a, std::uint32_t b) {
                         return balls_[a].center[axis] < balls_[b].center[axis];
                       });
      const auto child = static_cast<std::uint32_t>(nodes_.size());
      nodes_[t.node].first = child;
      nodes_[t.node].count = 0;
      nodes_.push_back({});
      nodes_.push_back({});
      tasks.push_back({child, t.begin, mid});
      tasks.push_back({child + 1, mid, t.end});
    }
  }

  std::vector<Ball> balls_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace deflect
