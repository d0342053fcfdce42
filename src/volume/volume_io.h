#pragma once
// What every volume reader shares: errors that name the file, the memory limit
// checked before anything is allocated, and a byte stream over a file region
// that is either stored as is or gzip-compressed (zlib does the inflating).
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "volume/scalar_type.h"
#include "volume/volume_grid.h"

namespace deflect {

// "<file>: <what is wrong>". The scene loader prefixes the scene location.
class VolumeFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
[[noreturn]] void fail_volume(const std::filesystem::path& file, std::string_view what);

struct VolumeReadOptions {
  // Most memory a volume may take: --max-memory, or the volume's own
  // "max_memory_mb" in the scene.
  std::uint64_t max_bytes = 4ull << 30;
  // What the volume will hold per voxel: 4 for the float values.
  std::uint64_t bytes_per_voxel = 4;
  // Shaded dvr adds values with gradients (ShadingVolume, which says its size).
  bool shading_volume = false;
  // When set, files read besides the one named (a detached NRRD header's data
  // file) are added here, so no output may replace them.
  std::vector<std::filesystem::path>* files_read = nullptr;
};

// Refuses, with what is wrong, a path that is not a readable regular file:
// "no such file", "is a folder, not a volume file", "is not a regular file".
void check_volume_path(const std::filesystem::path& file);

// Refuses, before allocation, a grid too large for the limit or for size_t.
void check_volume_memory(const std::filesystem::path& file, const GridSize& size, const VolumeReadOptions& options);

enum class Compression { None, Gzip };

// Bytes of one file from a given offset on, inflated when gzip-compressed.
class ByteStream {
 public:
  ByteStream(const std::filesystem::path& file, std::uint64_t offset, Compression compression);
  ~ByteStream();
  ByteStream(const ByteStream&) = delete;
  ByteStream& operator=(const ByteStream&) = delete;

  // Reads up to n bytes; fewer only at the end of the data. Corrupt gzip data throws.
  std::size_t read(unsigned char* out, std::size_t n);
  // Skips n bytes; returns how many were there.
  std::uint64_t skip(std::uint64_t n);
  // For uncompressed data: the bytes left in the file; unknown for gzip.
  std::optional<std::uint64_t> plain_bytes_left() const;
  // For gzip data: whether the stream was read to its proper end (its CRC
  // and length checked), not cut off by the end of the file. True for plain data.
  bool ended_cleanly() const;

 private:
  struct Inflater;
  std::filesystem::path file_;
  std::FILE* in_ = nullptr;
  std::unique_ptr<Inflater> inflater_;
  std::uint64_t plain_left_ = 0;
};

// Whether the file (from `offset`) starts with the gzip magic bytes 1f 8b.
bool looks_gzipped(const std::filesystem::path& file, std::uint64_t offset = 0);

// Where and how a reader found the voxels: everything needed to fill a grid.
struct VoxelLayout {
  GridSize size{};
  ScalarType type = ScalarType::UInt8;
  Endian endian = Endian::Little;
  double slope = 1.0, intercept = 0.0;
  Compression compression = Compression::None;
  std::uint64_t file_offset = 0;  // where the (possibly compressed) stream starts in the file
  std::uint64_t offset = 0;       // of the first voxel within the (decompressed) stream
  // Refuse a file with more bytes than the voxels need (raw files: a sign of
  // wrong dimensions); headers that state their size leave it false.
  bool exact_size = false;
};

// Reads the voxels of `layout` from `file` in chunks (no second full-size
// buffer), converting to float; checks memory first and sizes as it goes.
std::vector<float> read_voxels(const std::filesystem::path& file, const VoxelLayout& layout,
                               const VolumeReadOptions& options);

// Refuses a singular voxel-to-world map ("inconsistent: ...").
void check_invertible(const std::filesystem::path& file, const Affine3& index_to_world);

// "181x217x181".
std::string size_text(const GridSize& size);

}  // namespace deflect
