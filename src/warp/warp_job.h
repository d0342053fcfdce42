#pragma once
// One `deflect warp` run: read the input, warp it (once, or once per frame of
// an animation with gravity grown from zero), write the results. Decoding,
// warping and encoding overlap (see row_progress.h). Outputs appear all at
// once or not at all: every file goes to a temporary sibling first and is
// renamed into place only after all of them were written.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "scene/memory_limit.h"
#include "warp/pixel_buffer.h"
#include "warp/warp_deflectors.h"
#include "warp/warp_io.h"
#include "warp/warp_options.h"

namespace deflect::warp {

struct WarpJob {
  std::filesystem::path input, output;
  std::vector<WarpDeflector> deflectors;
  WarpOptions options;
  int frames = 0;  // 0: one image at `output`; N >= 1: frames OUT_0000.ext ...
  WriteSettings write;
  std::uint64_t max_memory = default_memory_limit();  // --max-memory: input and output images together
};

struct WarpReport {
  PixelLayout layout;  // of the output
  bool alpha_added = false;
  std::vector<std::filesystem::path> written;
};

// "dir/out.png", 3 -> dir/out_0000.png, dir/out_0001.png, dir/out_0002.png.
std::vector<std::filesystem::path> frame_paths(const std::filesystem::path& output, int frames);

// Gravity factor of frame k of n: k / (n - 1), and 1 for a single frame.
double frame_factor(int k, int n);

// Throws InputError for bad input (unreadable image, formats that cannot hold
// it), std::runtime_error for failures while writing; nothing is left behind.
WarpReport run_warp_job(const WarpJob& job);

}  // namespace deflect::warp
