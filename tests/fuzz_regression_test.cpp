// Replays what the fuzzers found (fuzz/regressions/<target>/) and their seeds
// (fuzz/corpus/<target>/) through the fuzz targets' own entry points: each
// input must be read or refused with the reader's error, never crash or
// throw anything else. docs/reliability.md lists what each kept input found.
#include <gtest/gtest.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "entries/fuzz_entry.h"

namespace {

namespace fs = std::filesystem;
using deflect::fuzz::Target;

std::vector<fs::path> files_in(const fs::path& folder) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());  // a stable order for the failure messages
  return files;
}

std::vector<std::uint8_t> bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void replay(const Target& target, const fs::path& folder) {
  for (const fs::path& file : files_in(folder)) {
    SCOPED_TRACE(file.string());
    const std::vector<std::uint8_t> data = bytes_of(file);
    try {
      (void)target.entry(data);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not the reader's input error: " << e.what();
    }
  }
}

class FuzzRegression : public testing::TestWithParam<Target> {};

TEST_P(FuzzRegression, FoundInputsAreRefusedCleanly) {
  replay(GetParam(), fs::path(DEFLECT_SOURCE_DIR) / "fuzz" / "regressions" / std::string(GetParam().name));
}

TEST_P(FuzzRegression, SeedsAreReadOrRefusedCleanly) {
  const fs::path folder = fs::path(DEFLECT_SOURCE_DIR) / "fuzz" / "corpus" / std::string(GetParam().name);
  ASSERT_FALSE(files_in(folder).empty()) << "no seeds in " << folder;
  replay(GetParam(), folder);
}

std::string target_name(const testing::TestParamInfo<Target>& param_info) {
  return std::string(param_info.param.name);
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzRegression,
                         testing::ValuesIn(deflect::fuzz::targets().begin(), deflect::fuzz::targets().end()),
                         target_name);

}  // namespace
