#include "volume/nrrd_writer.h"

#include <fmt/format.h>
#include <zlib.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "core/located_error.h"
#include "image/temporary_file.h"
#include "volume/scalar_type.h"

namespace deflect {

void write_nrrd(const VolumeGrid& grid, const std::filesystem::path& target, const std::string& content) {
  const Affine3& m = grid.index_to_world();
  const auto axis = [&](int c) {
    return fmt::format("({:.17g},{:.17g},{:.17g})", m.linear(0, c), m.linear(1, c), m.linear(2, c));
  };
  std::string header = "NRRD0004\n# written by deflect\n";
  if (!content.empty()) header += "content: " + content + "\n";
  header += fmt::format("type: float\ndimension: 3\nspace: 3D-right-handed\nsizes: {} {} {}\n", grid.size()[0],
                        grid.size()[1], grid.size()[2]);
  header += fmt::format("space directions: {} {} {}\nspace origin: ({:.17g},{:.17g},{:.17g})\n", axis(0), axis(1),
                        axis(2), m.offset[0], m.offset[1], m.offset[2]);
  header += "kinds: domain domain domain\nendian: little\nencoding: gzip\n\n";

  TemporaryFile out(target);
  {
    std::FILE* f = std::fopen(out.path().c_str(), "wb");
    if (!f) throw LocatedError(fmt::format("{}: error: cannot write: {}", target.string(), std::strerror(errno)));
    const bool ok = std::fwrite(header.data(), 1, header.size(), f) == header.size();
    if (std::fclose(f) != 0 || !ok)
      throw LocatedError(fmt::format("{}: error: cannot write the header", target.string()));
  }
  // A gzip member appended after the text header, as NRRD's "encoding: gzip" expects.
  gzFile gz = gzopen(out.path().c_str(), "ab");
  if (!gz) throw LocatedError(fmt::format("{}: error: cannot write the data", target.string()));
  const std::vector<float>& values = grid.values();
  std::vector<unsigned char> chunk;
  bool ok = true;
  constexpr std::size_t kChunk = 1 << 18;
  for (std::size_t start = 0; start < values.size() && ok; start += kChunk) {
    const std::size_t n = std::min(kChunk, values.size() - start);
    chunk.resize(n * 4);
    for (std::size_t k = 0; k < n; ++k) {
      std::uint32_t bits;
      std::memcpy(&bits, &values[start + k], 4);
      for (int b = 0; b < 4; ++b) chunk[4 * k + b] = static_cast<unsigned char>(bits >> (8 * b));  // little-endian
    }
    ok = gzwrite(gz, chunk.data(), static_cast<unsigned>(chunk.size())) == static_cast<int>(chunk.size());
  }
  if (gzclose(gz) != Z_OK || !ok) throw LocatedError(fmt::format("{}: error: cannot write the data", target.string()));
  out.commit();
}

}  // namespace deflect
