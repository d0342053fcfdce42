#include "volume/volume_io.h"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "scene/memory_limit.h"
#include "volume/shading_volume.h"

namespace deflect {

void fail_volume(const std::filesystem::path& file, std::string_view what) {
  throw VolumeFileError(fmt::format("{}: {}", file.string(), what));
}

std::string size_text(const GridSize& size) { return fmt::format("{}x{}x{}", size[0], size[1], size[2]); }

void check_invertible(const std::filesystem::path& file, const Affine3& index_to_world) {
  try {
    (void)index_to_world.inverse();
  } catch (const std::invalid_argument& e) {
    fail_volume(file, std::string("inconsistent: ") + e.what());
  }
}

void check_volume_memory(const std::filesystem::path& file, const GridSize& size, const VolumeReadOptions& options) {
  for (int a = 0; a < 3; ++a)
    if (size[a] < 2)
      fail_volume(file, fmt::format("a {} grid is not a volume: every side needs 2 or more voxels", size_text(size)));
  // In floating point first: three 64-bit sides can overflow any integer product.
  const double bytes = static_cast<double>(size[0]) * static_cast<double>(size[1]) * static_cast<double>(size[2]) *
                           static_cast<double>(options.bytes_per_voxel) +
                       (options.shading_volume ? ShadingVolume::bytes_for(size) : 0.0);
  if (bytes > static_cast<double>(options.max_bytes) ||
      bytes > static_cast<double>(std::numeric_limits<std::size_t>::max() / 2))
    fail_volume(file, memory_excess(bytes, options.max_bytes,
                                    fmt::format("a {} volume ({} bytes a voxel)", size_text(size),
                                                options.bytes_per_voxel +
                                                    (options.shading_volume ? ShadingVolume::kBytesPerVoxel : 0))) +
                          (bytes < std::ldexp(1.0, 60)
                               ? fmt::format(" (or the volume's \"max_memory_mb\" to at least {})",
                                             static_cast<std::uint64_t>(std::ceil(bytes / (1 << 20))))
                               : ""));
  // Within the budget, but voxel indices along an axis are ints (VolumeGrid's cells, the march).
  for (int a = 0; a < 3; ++a)
    if (size[a] > std::numeric_limits<int>::max())
      fail_volume(file, fmt::format("unsupported: a {} grid; a side may have at most {} voxels", size_text(size),
                                    std::numeric_limits<int>::max()));
}

// zlib's inflate over the FILE*, accepting gzip streams only (windowBits 16 + 15);
// concatenated members (as `cat a.gz b.gz` makes) are read one after the other.
void check_volume_path(const std::filesystem::path& file) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(file, ec);
  if (std::filesystem::is_regular_file(st)) return;
  if (std::filesystem::is_directory(st)) fail_volume(file, "is a folder, not a volume file");
  if (std::filesystem::exists(st)) fail_volume(file, "is not a regular file");
  fail_volume(file, "no such file");
}

struct ByteStream::Inflater {
  z_stream z{};
  unsigned char buffer[1 << 16];
  bool ended = false;
  Inflater() {
    if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) throw std::runtime_error("zlib: inflateInit2 failed");
  }
  ~Inflater() { inflateEnd(&z); }
};

ByteStream::ByteStream(const std::filesystem::path& file, std::uint64_t offset, Compression compression)
    : file_(file) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) fail_volume(file, "cannot read the file: " + ec.message());
  in_ = std::fopen(file.c_str(), "rb");
  if (!in_) fail_volume(file, fmt::format("cannot open the file: {}", std::strerror(errno)));
  if (offset > size) {
    std::fclose(in_);
    in_ = nullptr;
    fail_volume(file, fmt::format("truncated: the data should start at byte {} but the file has {} bytes", offset,
                                  size));
  }
  if (std::fseek(in_, static_cast<long>(offset), SEEK_SET) != 0) {
    std::fclose(in_);
    in_ = nullptr;
    fail_volume(file, "cannot seek in the file");
  }
  plain_left_ = size - offset;
  if (compression == Compression::Gzip) inflater_ = std::make_unique<Inflater>();
}

ByteStream::~ByteStream() {
  if (in_) std::fclose(in_);
}

std::optional<std::uint64_t> ByteStream::plain_bytes_left() const {
  if (inflater_) return std::nullopt;
  return plain_left_;
}

bool ByteStream::ended_cleanly() const { return !inflater_ || inflater_->ended; }

std::size_t ByteStream::read(unsigned char* out, std::size_t n) {
  if (!inflater_) {
    const std::size_t got = std::fread(out, 1, n, in_);
    plain_left_ -= std::min<std::uint64_t>(plain_left_, got);
    return got;
  }
  Inflater& f = *inflater_;
  std::size_t done = 0;
  while (done < n && !f.ended) {
    if (f.z.avail_in == 0) {
      f.z.next_in = f.buffer;
      f.z.avail_in = static_cast<uInt>(std::fread(f.buffer, 1, sizeof f.buffer, in_));
      if (f.z.avail_in == 0) break;  // the file ends inside the gzip stream: truncated
    }
    const std::size_t want = std::min<std::size_t>(n - done, std::numeric_limits<uInt>::max());
    f.z.next_out = out + done;
    f.z.avail_out = static_cast<uInt>(want);
    const int rc = inflate(&f.z, Z_NO_FLUSH);
    done += want - f.z.avail_out;
    if (rc == Z_STREAM_END) {
      // Another gzip member may follow; anything else after the stream is ignored.
      if (f.z.avail_in == 0) {
        f.z.next_in = f.buffer;
        f.z.avail_in = static_cast<uInt>(std::fread(f.buffer, 1, sizeof f.buffer, in_));
      }
      if (f.z.avail_in >= 2 && f.z.next_in[0] == 0x1f && f.z.next_in[1] == 0x8b) {
        inflateReset(&f.z);
      } else {
        f.ended = true;
      }
    } else if (rc != Z_OK && rc != Z_BUF_ERROR) {
      fail_volume(file_, fmt::format("corrupt gzip data: {}", f.z.msg ? f.z.msg : zError(rc)));
    }
  }
  return done;
}

std::uint64_t ByteStream::skip(std::uint64_t n) {
  if (!inflater_) {
    const std::uint64_t k = std::min(n, plain_left_);
    std::fseek(in_, static_cast<long>(k), SEEK_CUR);
    plain_left_ -= k;
    return k;
  }
  unsigned char scratch[1 << 14];
  std::uint64_t done = 0;
  while (done < n) {
    const std::size_t got = read(scratch, static_cast<std::size_t>(std::min<std::uint64_t>(n - done, sizeof scratch)));
    if (got == 0) break;
    done += got;
  }
  return done;
}

bool looks_gzipped(const std::filesystem::path& file, std::uint64_t offset) {
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (!f) return false;
  unsigned char magic[2] = {0, 0};
  const bool ok = std::fseek(f, static_cast<long>(offset), SEEK_SET) == 0 && std::fread(magic, 1, 2, f) == 2;
  std::fclose(f);
  return ok && magic[0] == 0x1f && magic[1] == 0x8b;
}

namespace {

// A gzip stream does not say how much it inflates to, and a few hundred bytes
// can claim a header of gigabytes of voxels (found by fuzzing): inflate it
// once without keeping anything, so a short stream is refused before the
// grid is allocated, as a short uncompressed file is. This costs a second
// inflate of a good file, small next to the conversion and the render.
void check_inflated_size(const std::filesystem::path& file, const VoxelLayout& layout, std::uint64_t needed) {
  ByteStream probe(file, layout.file_offset, Compression::Gzip);
  const std::uint64_t wanted = layout.offset + needed;
  const std::uint64_t got = probe.skip(wanted);
  if (got < wanted)
    fail_volume(file, fmt::format("truncated: {} {} voxels need {} bytes from byte {} of the inflated data, but "
                                  "it ends after {}",
                                  size_text(layout.size), scalar_name(layout.type), needed, layout.offset,
                                  got > layout.offset ? got - layout.offset : 0));
  unsigned char extra = 0;
  if (layout.exact_size && probe.read(&extra, 1) == 1)
    fail_volume(file, fmt::format("inconsistent: the data holds more than the {} bytes that {} {} voxels need; check "
                                  "the dimensions, type and header size",
                                  needed, size_text(layout.size), scalar_name(layout.type)));
  // Whatever follows the voxels, to the stream's end: a file cut just before
  // the gzip trailer inflates every voxel, but its CRC was never checked.
  (void)probe.skip(std::numeric_limits<std::uint64_t>::max());
  if (!probe.ended_cleanly())
    fail_volume(file, "truncated: the gzip data stops before its end (the CRC and length that close it are missing)");
}

}  // namespace

std::vector<float> read_voxels(const std::filesystem::path& file, const VoxelLayout& layout,
                               const VolumeReadOptions& options) {
  check_volume_memory(file, layout.size, options);
  const std::uint64_t count = static_cast<std::uint64_t>(layout.size[0]) * layout.size[1] * layout.size[2];
  const std::size_t voxel = scalar_size(layout.type);
  const std::uint64_t needed = count * voxel;
  ByteStream in(file, layout.file_offset, layout.compression);
  // Uncompressed files are checked before the big allocation.
  if (auto left = in.plain_bytes_left()) {
    if (*left < layout.offset + needed)
      fail_volume(file, fmt::format("truncated: {} {} voxels need {} bytes from byte {}, but {}", size_text(layout.size),
                                    scalar_name(layout.type), needed, layout.file_offset + layout.offset,
                                    *left > layout.offset
                                        ? fmt::format("only {} follow", *left - layout.offset)
                                        : fmt::format("the file is only {} bytes long", layout.file_offset + *left)));
    if (layout.exact_size && *left > layout.offset + needed)
      fail_volume(file, fmt::format("inconsistent: {} {} voxels need {} bytes after a {}-byte header, but the file "
                                    "has {} more; check the dimensions, type and header size",
                                    size_text(layout.size), scalar_name(layout.type), needed,
                                    layout.file_offset + layout.offset, *left - layout.offset - needed));
  }
  if (layout.compression == Compression::Gzip) check_inflated_size(file, layout, needed);
  if (in.skip(layout.offset) != layout.offset)
    fail_volume(file, fmt::format("truncated: the data ends before the first voxel (byte {})", layout.offset));
  std::vector<float> values(static_cast<std::size_t>(count));
  std::vector<unsigned char> chunk(std::size_t{1} << 20);
  const std::size_t per_chunk = chunk.size() / voxel;
  for (std::uint64_t done = 0; done < count;) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(per_chunk, count - done));
    const std::size_t got = in.read(chunk.data(), n * voxel);
    if (got != n * voxel)
      fail_volume(file, fmt::format("truncated: {} {} voxels need {} bytes of data, but it ends after {}",
                                    size_text(layout.size), scalar_name(layout.type), needed, done * voxel + got));
    convert_scalars(chunk.data(), n, layout.type, layout.endian, layout.slope, layout.intercept,
                    values.data() + done);
    done += n;
  }
  return values;
}

}  // namespace deflect
