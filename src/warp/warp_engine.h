#pragma once
// The warp: output pixel p (centre (i + 0.5, j + 0.5), origin at the image's
// top-left corner, y down) shows the input at T_all(p), through the chosen
// filter and border rule. Pixels that no disc covers are copied, byte for
// byte; only the discs' rows spans are resampled, in parallel bands (TBB).
#include "core/deflector_field.h"
#include "warp/pixel_buffer.h"
#include "warp/row_progress.h"
#include "warp/warp_options.h"

namespace deflect::warp {

// `out` must have the layout of `in` (use with_alpha() first for a border
// that needs alpha). When `input_ready` is given, a band waits until the input
// rows it samples have been published there; when `output_done` is given, the
// count of finished output rows (a prefix) is published there as bands
// complete. Bands are then taken in order, so decoding, warping and encoding
// can run at the same time. If the input fails, `output_done` fails too and
// warp_image returns false.
bool warp_image(const PixelBuffer& in, PixelBuffer& out, const DeflectorField2& field,
                const WarpOptions& options, RowProgress* input_ready = nullptr,
                RowProgress* output_done = nullptr);

// A copy of `in` with an opaque alpha channel appended (the maximum value of
// the sample type), for --border transparent on images without alpha.
PixelBuffer with_alpha(const PixelBuffer& in);

}  // namespace deflect::warp
