#pragma once
// The fuzz targets' entry points. Each feeds one input through one reader of
// outside input the way the program does, and says whether the reader took
// it or refused it with the project's own error type. Anything else (another
// exception, a crash, a sanitizer report) is a finding. The libFuzzer binaries
// (fuzz/fuzzer_main.cpp) and the regression test
// (tests/fuzz_regression_test.cpp) share them, so a kept input is replayed
// through exactly the code that found it.
#include <cstdint>
#include <span>
#include <string_view>

namespace deflect::fuzz {

enum class Outcome { Accepted, Refused };
using Input = std::span<const std::uint8_t>;
using Entry = Outcome (*)(Input);

// The --max-memory the entries run under: well inside the fuzzers'
// -rss_limit_mb, so an input asking for more is refused as the command would
// refuse it on a small machine, and is not reported as running out of memory.
inline constexpr std::uint64_t kMemoryBudget = std::uint64_t{512} << 20;

// Scene text; after the first NUL byte, one "--set" assignment per line.
Outcome scene(Input data);
// A volume file, named .nii (NIfTI-1/2, gzip recognised by its bytes).
Outcome nifti(Input data);
// A volume file, named .nrrd; its header may name a detached file "data.raw".
Outcome nrrd(Input data);
// A scene's "raw" description; after the first NUL byte, the voxel file.
Outcome raw_volume(Input data);
// A mesh file; its name's extension is picked from its first bytes.
Outcome mesh(Input data);
// `--deflector` texts, one per line, then the foldover check.
Outcome deflector_arg(Input data);
// An image file for `warp`, decoded through ImageReader (the OpenImageIO
// module, and libpng directly for plain PNG files).
Outcome image(Input data);

struct Target {
  std::string_view name;  // also the folder under fuzz/corpus and fuzz/regressions
  Entry entry;
};
std::span<const Target> targets();

}  // namespace deflect::fuzz
