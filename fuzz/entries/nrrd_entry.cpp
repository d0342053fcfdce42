// NRRD files through the reader the scene loader uses for a .nrrd "file".
// The folder also holds "data.raw" (the bytes after the first NUL, if any)
// so a header with "data file: data.raw" reaches the detached-data path.
#include "scratch.h"
#include "volume_file_outcome.h"

namespace deflect::fuzz {

Outcome nrrd(Input data) {
  const auto folder = scratch_folder("nrrd");
  const auto file = write_scratch(folder, "input.nrrd", data);
  (void)write_scratch(folder, "data.raw", split_at_nul(data).tail);
  return read_volume_outcome(file);
}

}  // namespace deflect::fuzz
