#include "scene/memory_limit.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "core/ascii_lower.h"

namespace deflect {

std::uint64_t default_memory_limit() {
  constexpr std::uint64_t kGiB = std::uint64_t{1} << 30;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 4 * kGiB;  // unknown: a desktop's worth
  return std::max(kGiB, static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) / 2);
}

std::optional<std::uint64_t> parse_memory_size(std::string_view text) {
  const std::string s(text);
  if (s.empty() || !(std::isdigit(static_cast<unsigned char>(s[0])) || s[0] == '.')) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(s.c_str(), &end);
  std::string unit = ascii_lower(end);
  if (unit.size() > 1 && (unit.back() == 'b')) unit.pop_back();           // "GB", "GiB" -> "g", "gi"
  if (unit.size() == 2 && unit[1] == 'i') unit.pop_back();                 // "gi" -> "g"
  int shift = 0;
  if (unit == "" || unit == "b") shift = 0;
  else if (unit == "k") shift = 10;
  else if (unit == "m") shift = 20;
  else if (unit == "g") shift = 30;
  else if (unit == "t") shift = 40;
  else return std::nullopt;
  if (shift == 0 && value != std::floor(value)) return std::nullopt;  // "1.5" bytes: a unit was meant
  const double bytes = std::ldexp(value, shift);
  if (!(bytes >= 1) || bytes > 1.8e19) return std::nullopt;  // positive, and fits in 64 bits
  return static_cast<std::uint64_t>(bytes);
}

std::string format_bytes(double bytes) {
  if (bytes >= std::ldexp(1.0, 30)) return fmt::format("{:.1f} GiB", std::ldexp(bytes, -30));
  if (bytes >= std::ldexp(1.0, 20)) return fmt::format("{:.1f} MiB", std::ldexp(bytes, -20));
  return fmt::format("{:.0f} bytes", std::ceil(bytes));
}

std::string memory_excess(double bytes, std::uint64_t limit, std::string_view what) {
  if (bytes <= static_cast<double>(limit)) return {};
  // Past an exbibyte no machine has the memory: say so rather than suggest a size.
  if (!(bytes < std::ldexp(1.0, 60)))
    return fmt::format("{} needs {:.3g} bytes, more than the memory limit of {} and more than any machine has", what,
                       bytes, format_bytes(static_cast<double>(limit)));
  // Suggest whole GiB (or MiB for small needs), rounded up so the suggestion works.
  const std::string raise = bytes >= std::ldexp(1.0, 30)
                                ? fmt::format("{}G", static_cast<std::uint64_t>(std::ceil(std::ldexp(bytes, -30))))
                                : fmt::format("{}M", static_cast<std::uint64_t>(std::ceil(std::ldexp(bytes, -20))));
  return fmt::format("{} needs {}, more than the memory limit of {}; if the machine has the memory, raise it "
                     "with --max-memory {}",
                     what, format_bytes(bytes), format_bytes(static_cast<double>(limit)), raise);
}

}  // namespace deflect
