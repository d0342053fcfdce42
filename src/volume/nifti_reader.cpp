// NIfTI-1 (348-byte header) and NIfTI-2 (540-byte header), parsed here from the
// published layouts (nifti1.h, nifti2.h) rather than through niftilib: the
// reader needs only a dozen fields, and owning the parse lets every refusal
// say exactly which field is wrong. zlib inflates .nii.gz.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "volume/volume_readers.h"

namespace deflect {
namespace {

struct Header {
  int version = 1;
  Endian endian = Endian::Little;
  std::int64_t dim[8] = {};
  int datatype = 0, bitpix = 0;
  double pixdim[8] = {};
  double vox_offset = 0, slope = 0, intercept = 0;
  int units = 0;
  int qform_code = 0, sform_code = 0;
  double quatern[3] = {}, qoffset[3] = {};
  double srow[3][4] = {};
};

class Fields {
 public:
  Fields(const unsigned char* bytes, bool swap) : bytes_(bytes), swap_(swap) {}
  template <typename T>
  T get(std::size_t offset) const {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, bytes_ + offset, sizeof(T));
    if (swap_) std::reverse(raw, raw + sizeof(T));
    T v;
    std::memcpy(&v, raw, sizeof(T));
    return v;
  }

 private:
  const unsigned char* bytes_;
  bool swap_;
};

struct DataType {
  int code;
  const char* name;
  std::optional<ScalarType> type;
};

// NIfTI datatype codes; the last rows are valid NIfTI but not scalar voxels.
constexpr DataType kDataTypes[] = {
    {2, "uint8", ScalarType::UInt8},       {256, "int8", ScalarType::Int8},
    {4, "int16", ScalarType::Int16},       {512, "uint16", ScalarType::UInt16},
    {8, "int32", ScalarType::Int32},       {768, "uint32", ScalarType::UInt32},
    {1024, "int64", ScalarType::Int64},    {1280, "uint64", ScalarType::UInt64},
    {16, "float32", ScalarType::Float32},  {64, "float64", ScalarType::Float64},
    {1, "binary (1 bit)", std::nullopt},   {32, "complex64", std::nullopt},
    {128, "rgb24", std::nullopt},          {1536, "float128", std::nullopt},
    {1792, "complex128", std::nullopt},    {2048, "complex256", std::nullopt},
    {2304, "rgba32", std::nullopt},
};

Header parse(const std::filesystem::path& file, const unsigned char* h, std::size_t got) {
  if (got < 4) fail_volume(file, fmt::format("truncated: {} bytes, too short for a NIfTI header", got));
  std::int32_t sizeof_hdr;
  std::memcpy(&sizeof_hdr, h, 4);
  Header out;
  bool swap = false;
  const auto is = [&](std::int32_t v) {
    unsigned char b[4];
    std::memcpy(b, &v, 4);
    std::reverse(b, b + 4);
    std::int32_t swapped;
    std::memcpy(&swapped, b, 4);
    if (sizeof_hdr == v) return true;
    if (swapped == sizeof_hdr) return swap = true;
    return false;
  };
  if (is(348)) out.version = 1;
  else if (is(540)) out.version = 2;
  else
    fail_volume(file, fmt::format("not a NIfTI file: sizeof_hdr is {} (NIfTI-1 has 348, NIfTI-2 has 540)", sizeof_hdr));
  const Endian native = native_endian();
  out.endian = !swap ? native : native == Endian::Little ? Endian::Big : Endian::Little;
  const std::size_t header_size = out.version == 1 ? 348 : 540;
  if (got < header_size)
    fail_volume(file, fmt::format("truncated: the NIfTI-{} header needs {} bytes, only {} are there", out.version,
                                  header_size, got));
  const Fields f(h, swap);
  if (out.version == 1) {
    const std::string magic(reinterpret_cast<const char*>(h + 344), 4);
    if (magic == std::string("ni1\0", 4))
      fail_volume(file, "a NIfTI-1 header for a separate .img file (magic \"ni1\"); only single-file .nii is supported");
    if (magic != std::string("n+1\0", 4)) fail_volume(file, "not a NIfTI-1 file: the magic at byte 344 is not \"n+1\"");
    for (int k = 0; k < 8; ++k) out.dim[k] = f.get<std::int16_t>(40 + 2 * k);
    out.datatype = f.get<std::int16_t>(70);
    out.bitpix = f.get<std::int16_t>(72);
    for (int k = 0; k < 8; ++k) out.pixdim[k] = f.get<float>(76 + 4 * k);
    out.vox_offset = f.get<float>(108);
    out.slope = f.get<float>(112);
    out.intercept = f.get<float>(116);
    out.units = h[123];
    out.qform_code = f.get<std::int16_t>(252);
    out.sform_code = f.get<std::int16_t>(254);
    for (int k = 0; k < 3; ++k) out.quatern[k] = f.get<float>(256 + 4 * k);
    for (int k = 0; k < 3; ++k) out.qoffset[k] = f.get<float>(268 + 4 * k);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) out.srow[r][c] = f.get<float>(280 + 16 * r + 4 * c);
  } else {
    const std::string magic(reinterpret_cast<const char*>(h + 4), 8);
    if (magic.compare(0, 4, std::string("ni2\0", 4)) == 0)
      fail_volume(file, "a NIfTI-2 header for a separate .img file (magic \"ni2\"); only single-file .nii is supported");
    if (magic != std::string("n+2\0\r\n\032\n", 8))
      fail_volume(file, "not a NIfTI-2 file: the magic at byte 4 is not \"n+2\\0\\r\\n\\032\\n\"");
    out.datatype = f.get<std::int16_t>(12);
    out.bitpix = f.get<std::int16_t>(14);
    for (int k = 0; k < 8; ++k) out.dim[k] = f.get<std::int64_t>(16 + 8 * k);
    for (int k = 0; k < 8; ++k) out.pixdim[k] = f.get<double>(104 + 8 * k);
    out.vox_offset = static_cast<double>(f.get<std::int64_t>(168));
    out.slope = f.get<double>(176);
    out.intercept = f.get<double>(184);
    out.qform_code = f.get<std::int32_t>(344);
    out.sform_code = f.get<std::int32_t>(348);
    for (int k = 0; k < 3; ++k) out.quatern[k] = f.get<double>(352 + 8 * k);
    for (int k = 0; k < 3; ++k) out.qoffset[k] = f.get<double>(376 + 8 * k);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) out.srow[r][c] = f.get<double>(400 + 32 * r + 8 * c);
    out.units = f.get<std::int32_t>(500);
  }
  return out;
}

// Quaternion (b, c, d), with a = sqrt(1 - b^2 - c^2 - d^2), to a rotation; as
// nifti1.h specifies, and with niftilib's renormalisation when a is ~0.
Mat3 quaternion_rotation(double b, double c, double d) {
  double a = 1.0 - (b * b + c * c + d * d);
  if (a < 1e-7) {
    const double s = 1.0 / std::sqrt(b * b + c * c + d * d);
    b *= s, c *= s, d *= s, a = 0.0;
  } else {
    a = std::sqrt(a);
  }
  Mat3 r;
  r(0, 0) = a * a + b * b - c * c - d * d, r(0, 1) = 2 * (b * c - a * d), r(0, 2) = 2 * (b * d + a * c);
  r(1, 0) = 2 * (b * c + a * d), r(1, 1) = a * a + c * c - b * b - d * d, r(1, 2) = 2 * (c * d - a * b);
  r(2, 0) = 2 * (b * d - a * c), r(2, 1) = 2 * (c * d + a * b), r(2, 2) = a * a + d * d - c * c - b * b;
  return r;
}

Affine3 voxel_to_world(const std::filesystem::path& file, const Header& h) {
  Affine3 m;
  if (h.sform_code > 0) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) m.linear(r, c) = h.srow[r][c];
      m.offset[r] = h.srow[r][3];
    }
  } else {
    for (int k = 1; k <= 3; ++k)
      if (!(h.pixdim[k] > 0) || !std::isfinite(h.pixdim[k]))
        fail_volume(file, fmt::format("inconsistent: pixdim[{}] = {} is not a voxel size (it must be positive)", k,
                                      h.pixdim[k]));
    if (h.qform_code > 0) {
      const Mat3 r = quaternion_rotation(h.quatern[0], h.quatern[1], h.quatern[2]);
      const double qfac = h.pixdim[0] < 0 ? -1.0 : 1.0;  // pixdim[0] = -1 flips k (left-handed index space)
      const double scale[3] = {h.pixdim[1], h.pixdim[2], h.pixdim[3] * qfac};
      for (int row = 0; row < 3; ++row) {
        for (int c = 0; c < 3; ++c) m.linear(row, c) = r(row, c) * scale[c];
        m.offset[row] = h.qoffset[row];
      }
    } else {
      for (int k = 0; k < 3; ++k) m.linear(k, k) = h.pixdim[k + 1];
    }
  }
  // xyzt_units: 1 metre, 2 millimetre, 3 micron; 0 (unknown) is taken as millimetres.
  const int space = h.units & 7;
  const double to_mm = space == 1 ? 1000.0 : space == 3 ? 1e-3 : 1.0;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m.linear(r, c) *= to_mm;
    m.offset[r] *= to_mm;
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(m.linear(r, c))) fail_volume(file, "inconsistent: the voxel-to-world matrix is not finite");
    if (!std::isfinite(m.offset[r])) fail_volume(file, "inconsistent: the voxel-to-world offset is not finite");
  }
  return m;
}

}  // namespace

VolumeGrid read_nifti(const std::filesystem::path& file, const VolumeReadOptions& options) {
  const Compression compression = looks_gzipped(file) ? Compression::Gzip : Compression::None;
  unsigned char bytes[540] = {};
  std::size_t got = 0;
  {
    ByteStream in(file, 0, compression);
    got = in.read(bytes, sizeof bytes);
  }
  // A gzip stream cut short inflates to less than a header: say so, not "N bytes".
  if (compression == Compression::Gzip && got < 348)
    fail_volume(file, fmt::format("truncated: its gzip data inflate to {} bytes and stop, too few for a NIfTI header "
                                  "(348 bytes or more)",
                                  got));
  const Header h = parse(file, bytes, got);

  const std::int64_t ndim = h.dim[0];
  if (ndim < 1 || ndim > 7) fail_volume(file, fmt::format("inconsistent: dim[0] = {} must lie in 1..7", ndim));
  for (int k = 1; k <= ndim; ++k)
    if (h.dim[k] < 1) fail_volume(file, fmt::format("inconsistent: dim[{}] = {} must be positive", k, h.dim[k]));
  if (ndim < 3) fail_volume(file, fmt::format("a {}-D image, not a volume (dim[0] = {})", ndim, ndim));
  // Counted in floating point: NIfTI-2's 64-bit dims overflow an integer product.
  double frames = 1;
  for (int k = 4; k <= ndim; ++k) frames *= static_cast<double>(h.dim[k]);
  // NIfTI keeps dim[5] for the values of one voxel (vectors, displacement fields).
  if (ndim >= 5 && h.dim[5] > 1)
    fail_volume(file, fmt::format("unsupported: {} values per voxel (dim[5], a vector or multi-component image); "
                                  "only scalar volumes are supported", h.dim[5]));
  if (frames > 1)
    fail_volume(file, fmt::format("unsupported: {:.0f} volumes in one file (dim[4..7]); only single 3-D volumes are "
                                  "supported", frames));

  const DataType* type = nullptr;
  for (const DataType& t : kDataTypes)
    if (t.code == h.datatype) type = &t;
  if (!type) fail_volume(file, fmt::format("unsupported: unknown NIfTI datatype {}", h.datatype));
  if (!type->type)
    fail_volume(file, fmt::format("unsupported: datatype {} ({}); only scalar integer and float voxels are supported",
                                  h.datatype, type->name));
  const int bits = static_cast<int>(8 * scalar_size(*type->type));
  if (h.bitpix != bits)
    fail_volume(file, fmt::format("inconsistent: bitpix is {} but datatype {} ({}) has {} bits", h.bitpix,
                                  h.datatype, type->name, bits));
  const double header_size = h.version == 1 ? 348 : 540;
  // The upper bound keeps the conversion to an integer defined (NIfTI-1 stores
  // a float, which may be 1e30); no file is 2^53 bytes long anyway.
  if (!(h.vox_offset >= header_size && h.vox_offset <= 0x1p53) || h.vox_offset != std::floor(h.vox_offset))
    fail_volume(file, fmt::format("inconsistent: vox_offset {} must be a whole byte offset past the {}-byte header",
                                  h.vox_offset, header_size));

  VoxelLayout layout;
  layout.size = {h.dim[1], h.dim[2], h.dim[3]};
  layout.type = *type->type;
  layout.endian = h.endian;
  // scl_slope = 0 (or not finite) means "no scaling" (nifti1.h).
  // A non-finite intercept counts as 0 (niftilib's reading), leaving the slope.
  if (h.slope != 0 && std::isfinite(h.slope)) {
    layout.slope = h.slope;
    layout.intercept = std::isfinite(h.intercept) ? h.intercept : 0.0;
  }
  layout.compression = compression;
  layout.offset = static_cast<std::uint64_t>(h.vox_offset);
  const Affine3 affine = voxel_to_world(file, h);
  check_invertible(file, affine);  // before reading what might be gigabytes
  return VolumeGrid(layout.size, read_voxels(file, layout, options), affine);
}

}  // namespace deflect
