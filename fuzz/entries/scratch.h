#pragma once
// The readers take file names, so fuzz inputs are written to files first:
// one private folder per process (several fuzzers may run at once), removed
// when the process ends normally.
#include <filesystem>
#include <string_view>

#include "fuzz_entry.h"

namespace deflect::fuzz {

// The process's folder, with `sub` (created, emptied) below it: each target
// has its own, so what one input left there cannot change another's result.
std::filesystem::path scratch_folder(std::string_view sub);
// Writes `bytes` to `folder / name` and returns the path.
std::filesystem::path write_scratch(const std::filesystem::path& folder, std::string_view name, Input bytes);

// The bytes before the first NUL, and those after it (empty when there is none).
struct Split {
  Input head, tail;
};
Split split_at_nul(Input data);

}  // namespace deflect::fuzz
