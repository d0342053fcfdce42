#include "core/utf8.h"

namespace deflect {

std::string valid_utf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t k = 0; k < text.size();) {
    const auto b = static_cast<unsigned char>(text[k]);
    const int extra = b < 0x80 ? 0 : (b >> 5) == 0x6 ? 1 : (b >> 4) == 0xe ? 2 : (b >> 3) == 0x1e ? 3 : -1;
    bool ok = extra >= 0 && k + static_cast<std::size_t>(extra) < text.size();
    for (int i = 1; ok && i <= extra; ++i) ok = (static_cast<unsigned char>(text[k + i]) >> 6) == 0x2;
    // Overlong forms and surrogates are not UTF-8 either.
    if (ok && extra == 1) ok = b >= 0xc2;
    if (ok && extra == 2) {
      const auto c = static_cast<unsigned char>(text[k + 1]);
      ok = !(b == 0xe0 && c < 0xa0) && !(b == 0xed && c >= 0xa0);
    }
    if (ok && extra == 3) {
      const auto c = static_cast<unsigned char>(text[k + 1]);
      ok = b <= 0xf4 && !(b == 0xf0 && c < 0x90) && !(b == 0xf4 && c >= 0x90);
    }
    if (!ok) {
      out += '?';
      ++k;
      continue;
    }
    out.append(text.substr(k, static_cast<std::size_t>(extra) + 1));
    k += static_cast<std::size_t>(extra) + 1;
  }
  return out;
}

}  // namespace deflect
