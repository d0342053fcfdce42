#pragma once
// What the NIfTI and NRRD entries share: a volume file read as the scene
// loader reads a "file", under the entries' memory budget (a header may ask
// for anything), taken or refused with the readers' own error.
#include <filesystem>

#include "fuzz_entry.h"
#include "volume/volume_readers.h"

namespace deflect::fuzz {

inline Outcome read_volume_outcome(const std::filesystem::path& file) {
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
