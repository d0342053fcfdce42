#pragma once
// Volume file readers. Each returns a grid with its voxel-to-world map, or
// throws VolumeFileError naming the file and what is wrong with it.
#include <filesystem>

#include "volume/volume_io.h"

namespace deflect {

// NIfTI-1 and NIfTI-2, single file (.nii, .nii.gz), either byte order.
// Voxel-to-world from the sform when sform_code > 0, else the qform when
// qform_code > 0, else pixdim scaling; scl_slope/scl_inter applied; lengths in
// millimetres (xyzt_units in metres or microns are converted).
VolumeGrid read_nifti(const std::filesystem::path& file, const VolumeReadOptions& options);

// NRRD with the data attached (.nrrd) or in a detached file (.nhdr), raw or
// gzip encoding; "space directions" and "space origin" (or "spacings").
// LPS and LAS spaces are turned into RAS, NIfTI's world, so the same data
// stored either way lands in the same place.
VolumeGrid read_nrrd(const std::filesystem::path& file, const VolumeReadOptions& options);

// Headerless voxels described by the scene; gzip-compressed data is recognised.
struct RawVolumeSpec {
  GridSize size{};
  ScalarType type = ScalarType::UInt8;
  Endian endian = Endian::Little;
  Vec3 spacing = splat<3>(1.0);
  Vec3 origin{};
  std::uint64_t header_bytes = 0;  // skipped before the first voxel
};
VolumeGrid read_raw(const std::filesystem::path& file, const RawVolumeSpec& spec, const VolumeReadOptions& options);

// By extension: .nii/.nii.gz, .nrrd/.nhdr. Other names are refused with the list.
VolumeGrid read_volume_file(const std::filesystem::path& file, const VolumeReadOptions& options);

}  // namespace deflect
