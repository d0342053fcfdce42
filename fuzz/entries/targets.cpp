#include "fuzz_entry.h"

namespace deflect::fuzz {

std::span<const Target> targets() {
  static constexpr Target kTargets[] = {
      {"scene", scene},      {"nifti", nifti}, {"nrrd", nrrd},   {"raw_volume", raw_volume},
      {"mesh", mesh},        {"deflector_arg", deflector_arg}, {"image", image},
  };
  return kTargets;
}

}  // namespace deflect::fuzz
