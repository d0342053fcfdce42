#pragma once
// The data lines of an ASCII mesh file (OFF, PLY), for the checks before
// assimp reads it (off_body.h, ply_body.h).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace deflect {

// Calls visit(line, cut) for the data lines of an ASCII file from byte
// `offset` on (lines holding more than blanks; with `comments`, not starting
// with '#'), until it returns false; returns how many it was given. Read in
// chunks, and only a line's first 64 KiB are kept (cut: it was longer): a
// broken file may be one endless line.
template <typename Visit>
unsigned long long visit_data_lines(const std::filesystem::path& file, std::uint64_t offset, bool comments,
                                    Visit&& visit) {
  std::ifstream in(file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset));
  constexpr std::size_t kKeep = std::size_t{1} << 16;
  std::vector<char> chunk(std::size_t{1} << 20);
  std::string line;
  bool cut = false;
  unsigned long long n = 0;
  bool more = true;
  const auto end_line = [&] {
    const auto first = line.find_first_not_of(" \t\r");
    if (first != std::string::npos && !(comments && line[first] == '#')) {
      ++n;
      more = visit(line, cut);
    }
    line.clear();
    cut = false;
  };
  while (more && in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    for (std::size_t i = 0; i < got && more; ++i) {
      if (chunk[i] == '\n') end_line();
      else if (line.size() < kKeep) line.push_back(chunk[i]);
      else cut = true;
    }
  }
  if (more && !line.empty()) end_line();
  return n;
}

}  // namespace deflect
