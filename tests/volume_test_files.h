#pragma once
// Volume files written byte by byte for the reader tests, from the published
// layouts (nifti1.h, nifti2.h, the NRRD format page), independently of the
// readers: offsets are spelled out here, gzip goes through zlib's gz* API.
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace deflect::test {

using Bytes = std::vector<unsigned char>;

// One folder per test process, removed when the process ends.
inline std::filesystem::path scratch_dir() {
  struct Folder {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("deflect_volume_test_" + std::to_string(::getpid()));
    Folder() { std::filesystem::create_directories(path); }
    ~Folder() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Folder folder;
  return folder.path;
}

inline std::filesystem::path write_file(const std::string& name, const Bytes& bytes) {
  const auto path = scratch_dir() / name;
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return path;
}

inline std::filesystem::path write_gzip(const std::string& name, const Bytes& bytes) {
  const auto path = scratch_dir() / name;
  gzFile f = gzopen(path.c_str(), "wb");
  gzwrite(f, bytes.data(), static_cast<unsigned>(bytes.size()));
  gzclose(f);
  return path;
}

inline Bytes read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

// Stores a value at a byte offset, little- or big-endian.
template <typename T>
void put(Bytes& b, std::size_t offset, T value, bool big_endian = false) {
  if (b.size() < offset + sizeof(T)) b.resize(offset + sizeof(T));
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (big_endian) std::reverse(raw, raw + sizeof(T));
  std::memcpy(b.data() + offset, raw, sizeof(T));
}

template <typename T>
Bytes pack(const std::vector<T>& values, bool big_endian = false) {
  Bytes out;
  for (std::size_t k = 0; k < values.size(); ++k) put(out, k * sizeof(T), values[k], big_endian);
  return out;
}

struct NiftiFields {
  std::int64_t dim[8] = {3, 3, 4, 5, 1, 1, 1, 1};
  int datatype = 4, bitpix = 16;  // int16
  double pixdim[8] = {1, 1, 1, 1, 0, 0, 0, 0};
  double vox_offset = 352;
  double slope = 1, intercept = 0;
  int units = 2;  // millimetres
  int qform_code = 0, sform_code = 0;
  double quatern[3] = {0, 0, 0}, qoffset[3] = {0, 0, 0};
  double srow[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
  bool big_endian = false;
};

inline Bytes nifti1_header(const NiftiFields& f) {
  Bytes h(352, 0);
  const bool be = f.big_endian;
  put<std::int32_t>(h, 0, 348, be);
  for (int k = 0; k < 8; ++k) put<std::int16_t>(h, 40 + 2 * k, static_cast<std::int16_t>(f.dim[k]), be);
  put<std::int16_t>(h, 70, static_cast<std::int16_t>(f.datatype), be);
  put<std::int16_t>(h, 72, static_cast<std::int16_t>(f.bitpix), be);
  for (int k = 0; k < 8; ++k) put<float>(h, 76 + 4 * k, static_cast<float>(f.pixdim[k]), be);
  put<float>(h, 108, static_cast<float>(f.vox_offset), be);
  put<float>(h, 112, static_cast<float>(f.slope), be);
  put<float>(h, 116, static_cast<float>(f.intercept), be);
  h[123] = static_cast<unsigned char>(f.units);
  put<std::int16_t>(h, 252, static_cast<std::int16_t>(f.qform_code), be);
  put<std::int16_t>(h, 254, static_cast<std::int16_t>(f.sform_code), be);
  for (int k = 0; k < 3; ++k) put<float>(h, 256 + 4 * k, static_cast<float>(f.quatern[k]), be);
  for (int k = 0; k < 3; ++k) put<float>(h, 268 + 4 * k, static_cast<float>(f.qoffset[k]), be);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) put<float>(h, 280 + 16 * r + 4 * c, static_cast<float>(f.srow[r][c]), be);
  std::memcpy(h.data() + 344, "n+1\0", 4);
  h.resize(static_cast<std::size_t>(f.vox_offset), 0);
  return h;
}

inline Bytes nifti2_header(const NiftiFields& f) {
  Bytes h(544, 0);
  const bool be = f.big_endian;
  put<std::int32_t>(h, 0, 540, be);
  std::memcpy(h.data() + 4, "n+2\0\r\n\032\n", 8);
  put<std::int16_t>(h, 12, static_cast<std::int16_t>(f.datatype), be);
  put<std::int16_t>(h, 14, static_cast<std::int16_t>(f.bitpix), be);
  for (int k = 0; k < 8; ++k) put<std::int64_t>(h, 16 + 8 * k, f.dim[k], be);
  for (int k = 0; k < 8; ++k) put<double>(h, 104 + 8 * k, f.pixdim[k], be);
  put<std::int64_t>(h, 168, static_cast<std::int64_t>(f.vox_offset), be);
  put<double>(h, 176, f.slope, be);
  put<double>(h, 184, f.intercept, be);
  put<std::int32_t>(h, 344, f.qform_code, be);
  put<std::int32_t>(h, 348, f.sform_code, be);
  for (int k = 0; k < 3; ++k) put<double>(h, 352 + 8 * k, f.quatern[k], be);
  for (int k = 0; k < 3; ++k) put<double>(h, 376 + 8 * k, f.qoffset[k], be);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) put<double>(h, 400 + 32 * r + 8 * c, f.srow[r][c], be);
  put<std::int32_t>(h, 500, f.units, be);
  h.resize(static_cast<std::size_t>(f.vox_offset), 0);
  return h;
}

inline Bytes concat(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

inline Bytes text(const std::string& s) { return Bytes(s.begin(), s.end()); }

}  // namespace deflect::test
