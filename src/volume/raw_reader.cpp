// Headerless voxel files described in the scene, and the choice of reader by
// file name.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "core/ascii_lower.h"
#include "volume/volume_readers.h"

namespace deflect {

VolumeGrid read_raw(const std::filesystem::path& file, const RawVolumeSpec& spec, const VolumeReadOptions& options) {
  check_volume_path(file);
  VoxelLayout layout;
  layout.size = spec.size;
  layout.type = spec.type;
  layout.endian = spec.endian;
  layout.compression = looks_gzipped(file) ? Compression::Gzip : Compression::None;
  layout.offset = spec.header_bytes;
  // Nothing in a raw file confirms the dimensions: a size mismatch either way
  // is most likely a wrong dimension or type in the scene, so it is refused.
  layout.exact_size = true;
  Affine3 affine;
  for (int a = 0; a < 3; ++a) affine.linear(a, a) = spec.spacing[a];
  affine.offset = spec.origin;
  check_invertible(file, affine);
  return VolumeGrid(layout.size, read_voxels(file, layout, options), affine);
}

VolumeGrid read_volume_file(const std::filesystem::path& file, const VolumeReadOptions& options) {
  const std::string name = ascii_lower(file.filename().string());
  const auto ends_with = [&](const char* suffix) {
    const std::string s(suffix);
    return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  check_volume_path(file);
  if (ends_with(".nii") || ends_with(".nii.gz")) return read_nifti(file, options);
  if (ends_with(".nrrd") || ends_with(".nhdr")) return read_nrrd(file, options);
  fail_volume(file, "unsupported file type: use .nii or .nii.gz (NIfTI-1/2), .nrrd or .nhdr (NRRD), or give "
                    "\"raw\": {\"dimensions\", \"type\", ...} for headerless voxels");
}

}  // namespace deflect
