// NRRD files through the reader the scene loader uses for a .nrrd "file".
// The folder also holds "data.raw" (the bytes after the first NUL, if any)
// so a header with "data file: data.raw" reaches the detached-data path.
#include "scratch.h"
#include "volume/volume_readers.h"

namespace deflect::fuzz {

Outcome nrrd(Input data) {
  const auto folder = scratch_folder("nrrd");
  const auto file = write_scratch(folder, "input.nrrd", data);
  (void)write_scratch(folder, "data.raw", split_at_nul(data).tail);
  try {
    VolumeReadOptions options;
    options.max_bytes = kMemoryBudget;
    (void)read_volume_file(file, options);
    return Outcome::Accepted;
  } catch (const VolumeFileError&) {
    return Outcome::Refused;
  }
}

}  // namespace deflect::fuzz
