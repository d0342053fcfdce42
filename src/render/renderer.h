#pragma once
// Renders a scene in parallel tiles. Every pixel depends only on its own
// coordinates, so the image is the same bytes for any number of threads.
#include "image/image.h"
#include "render/scene.h"

namespace deflect {

struct RenderOptions {
  int threads = 0;        // 0: all cores
  bool progress = false;  // draw a progress bar on stderr
  // On SIGINT/SIGTERM, return the tiles finished so far (the rest transparent
  // black) instead of throwing Interrupted; RenderStats says so.
  bool keep_partial = false;
};

struct RenderStats {
  std::size_t truncated_rays = 0;  // rays whose flattening ran out of pieces
  std::size_t tiles_done = 0, tiles_total = 0;
  std::size_t pixels_done = 0;  // finished, all their samples taken
  int interrupted_by = 0;  // the signal that stopped a keep_partial render, else 0
};

// Throws Interrupted when a signal stops it, unless options.keep_partial, and
// std::invalid_argument for a scene outside the renderer's limits (a film side
// outside 1..kMaxFilmSide, spp outside 1..kMaxSpp, a tolerance not > 0, a
// field of view outside (0, 180) degrees), which
// only a scene built or changed in code can be: the loader refuses the rest.
Image render(const Scene& scene, const RenderOptions& options = {}, RenderStats* stats = nullptr);

// Film offset (sx, sy) in [0,1)^2 of sample s of pixel (i, j): the centre for a
// single sample, else stratified jitter from a hash (deterministic, thread-free).
std::pair<double, double> sample_offset(int i, int j, int s, int spp);

// The same in two steps, for a loop over a pixel's samples: the pixel's shift
// of the pattern (a hash of i and j) once, then each sample.
struct PixelShift {
  double x = 0, y = 0;
};
PixelShift pixel_shift(int i, int j);
std::pair<double, double> sample_offset(const PixelShift& shift, int s, int spp);

}  // namespace deflect
