// NIfTI files through the reader the scene loader uses for a .nii "file",
// under the entries' memory budget: a header may ask for anything.
#include "scratch.h"
#include "volume/volume_readers.h"

namespace deflect::fuzz {

Outcome nifti(Input data) {
  const auto file = write_scratch(scratch_folder("nifti"), "input.nii", data);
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
