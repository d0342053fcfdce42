#include "warp/exr_header_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>

namespace deflect::warp {
namespace {

constexpr unsigned char kMagic[4] = {0x76, 0x2f, 0x31, 0x01};
constexpr std::uint32_t kLongNames = 0x400, kMultiPart = 0x1000;

struct Closer {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, Closer>;

bool read_u32(std::FILE* f, std::uint32_t& v) {
  unsigned char b[4];
  if (std::fread(b, 1, 4, f) != 4) return false;
  v = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
  return true;
}

// A NUL-ended string of at most `limit` characters; false if the file ends
// first or it runs longer.
bool read_name(std::FILE* f, std::size_t limit, std::string& out) {
  out.clear();
  for (;;) {
    const int c = std::fgetc(f);
    if (c == EOF) return false;
    if (c == 0) return true;
    if (out.size() == limit) return false;
    out += static_cast<char>(c);
  }
}

}  // namespace

std::optional<std::string> exr_header_problem(const std::filesystem::path& file) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  const File f(std::fopen(file.c_str(), "rb"));
  if (ec || !f) return std::nullopt;  // the reader says why it cannot open it
  unsigned char magic[4];
  if (std::fread(magic, 1, 4, f.get()) != 4 || !std::equal(magic, magic + 4, kMagic)) return std::nullopt;  // not EXR
  std::uint32_t version = 0;
  if (!read_u32(f.get(), version)) return "the header ends before its version";
  // Names are up to 31 bytes, or 255 with the long-names flag.
  const std::size_t limit = (version & kLongNames) ? 255 : 31;
  const bool parts = (version & kMultiPart) != 0;
  std::string name, type;
  for (int header = 0;; ++header) {
    for (int attributes = 0;; ++attributes) {
      if (!read_name(f.get(), limit, name))
        return fmt::format("header {}: an attribute name is cut off or longer than {} bytes", header, limit);
      if (name.empty()) break;  // this header's end
      if (!read_name(f.get(), limit, type))
        return fmt::format("attribute '{}': its type name is cut off or longer than {} bytes", name, limit);
      std::uint32_t bytes = 0;
      if (!read_u32(f.get(), bytes)) return fmt::format("attribute '{}': the file ends before its size", name);
      const long at = std::ftell(f.get());
      if (at < 0) return std::nullopt;
      const std::uintmax_t left = size - static_cast<std::uintmax_t>(at);
      if (bytes > 0x7fffffffu) return fmt::format("attribute '{}' ({}) claims {} bytes, 2 GiB or more", name, type, bytes);
      if (bytes > left)
        return fmt::format("attribute '{}' ({}) claims {} bytes, but only {} follow", name, type, bytes, left);
      if (std::fseek(f.get(), static_cast<long>(bytes), SEEK_CUR) != 0) return std::nullopt;
    }
    if (!parts) return std::nullopt;
    const int next = std::fgetc(f.get());
    if (next == EOF) return "the list of parts never ends";
    if (next == 0) return std::nullopt;  // the empty header ending the list
    std::ungetc(next, f.get());
  }
}

}  // namespace deflect::warp
