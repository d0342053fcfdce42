#pragma once
// Triangles the baker has set aside: nothing of their own needs splitting, but
// a neighbour's mark may still reach one of their edges, and then they must
// come back (or a T-junction would open). Setting them aside keeps every pass
// of the baker proportional to the refinement front, not to the mesh.
#include <algorithm>
#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace deflect {

class ParkedTriangles {
 public:
  using Triangle = std::array<std::uint32_t, 3>;
  using Edges = std::array<std::uint64_t, 3>;  // the triangle's edge keys

  // Parks a triangle. Call seal() after the first (bulk) batch: its index is a
  // sorted array, cheaper than a hash map for the many triangles no field reaches.
  void park(const Triangle& t, const Edges& edges) {
    const auto k = static_cast<std::uint32_t>(triangles_.size());
    triangles_.push_back(t);
    parked_.push_back(true);
    ++count_;
    for (std::uint64_t e : edges) {
      if (sealed_) recent_.emplace(e, k);
      else bulk_.push_back({e, k});
    }
  }
  void seal() {
    std::sort(bulk_.begin(), bulk_.end());
    sealed_ = true;
  }

  // Takes back every parked triangle on `edge`, calling back(triangle) for each.
  template <typename Back>
  void unpark_on(std::uint64_t edge, Back&& back) {
    for (auto it = std::lower_bound(bulk_.begin(), bulk_.end(), std::pair<std::uint64_t, std::uint32_t>{edge, 0});
         it != bulk_.end() && it->first == edge; ++it)
      take(it->second, back);
    const auto [first, last] = recent_.equal_range(edge);
    for (auto it = first; it != last; ++it) take(it->second, back);
  }

  std::size_t size() const { return count_; }

  template <typename Visit>
  void for_each(Visit&& visit) const {
    for (std::size_t k = 0; k < triangles_.size(); ++k)
      if (parked_[k]) visit(triangles_[k]);
  }

 private:
  template <typename Back>
  void take(std::uint32_t k, Back& back) {
    if (!parked_[k]) return;
    parked_[k] = false;
    --count_;
    back(triangles_[k]);
  }

  std::vector<Triangle> triangles_;
  std::vector<bool> parked_;
  std::size_t count_ = 0;
  bool sealed_ = false;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> bulk_;    // sorted after seal()
  std::unordered_multimap<std::uint64_t, std::uint32_t> recent_;  // parked after seal()
};

}  // namespace deflect
