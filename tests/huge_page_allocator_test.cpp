// The huge-page allocator behind the shading volume: every block it hands out
// must be usable memory, large blocks aligned to 2 MiB whether or not the
// kernel grants huge pages, and a refused madvise must change nothing.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <vector>

#include "volume/huge_page_allocator.h"

namespace deflect {
namespace {

TEST(HugePageAllocator, SmallAndLargeBlocksHoldTheirData) {
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{1000}, std::size_t{3} << 20}) {
    std::vector<std::uint32_t, HugePageAllocator<std::uint32_t>> v(n);
    std::iota(v.begin(), v.end(), 0u);
    for (std::size_t i = 0; i < n; i += 4093) ASSERT_EQ(v[i], i);
    const auto address = reinterpret_cast<std::uintptr_t>(v.data());
    if (n * sizeof(std::uint32_t) >= kHugePage) {
      EXPECT_EQ(address % kHugePage, 0u) << n;
    } else if (n > 0) {
      EXPECT_EQ(address % alignof(std::max_align_t), 0u) << n;
    }
  }
}

TEST(HugePageAllocator, RefusedAdviceIsHarmless) {
  // Not page-aligned: madvise refuses (EINVAL); nothing else may happen.
  std::vector<char> plain(8192, 'x');
  EXPECT_FALSE(advise_huge_pages(plain.data() + 1, 100));
  EXPECT_FALSE(advise_huge_pages(nullptr, 100));
  for (char c : plain) ASSERT_EQ(c, 'x');
}

TEST(HugePageAllocator, RejectsImpossibleSizes) {
  HugePageAllocator<double> a;
  EXPECT_THROW((void)a.allocate(static_cast<std::size_t>(-1) / 4), std::bad_array_new_length);
}

}  // namespace
}  // namespace deflect
