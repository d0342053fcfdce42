#include "scratch.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <string>

namespace deflect::fuzz {
namespace {

struct ProcessFolder {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("deflect_fuzz_" + std::to_string(::getpid()));
  ProcessFolder() { std::filesystem::create_directories(path); }
  ~ProcessFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

}  // namespace

std::filesystem::path scratch_folder(std::string_view sub) {
  static const ProcessFolder root;
  const std::filesystem::path folder = root.path / sub;
  // Emptied rather than reused: a detached NRRD data file from the last input
  // must not be found by the next one.
  std::error_code ec;
  std::filesystem::remove_all(folder, ec);
  std::filesystem::create_directories(folder);
  return folder;
}

std::filesystem::path write_scratch(const std::filesystem::path& folder, std::string_view name, Input bytes) {
  const std::filesystem::path path = folder / name;
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("fuzz: cannot write " + path.string());  // the harness, not a finding
  return path;
}

Split split_at_nul(Input data) {
  const auto nul = std::find(data.begin(), data.end(), std::uint8_t{0});
  if (nul == data.end()) return {data, {}};
  const auto at = static_cast<std::size_t>(nul - data.begin());
  return {data.first(at), data.subspan(at + 1)};
}

}  // namespace deflect::fuzz
