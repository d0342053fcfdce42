// NIfTI files through the reader the scene loader uses for a .nii "file".
#include "scratch.h"
#include "volume_file_outcome.h"

namespace deflect::fuzz {

Outcome nifti(Input data) { return read_volume_outcome(write_scratch(scratch_folder("nifti"), "input.nii", data)); }

}  // namespace deflect::fuzz
