// Encoding a sequence frame after frame with δ that is stable in time.
//
// encode_frame() estimates every frame afresh, so δ on a static background flickers by the
// estimate's own noise: that costs bits in the video profile (prediction fails where nothing
// moved) and makes the scene shimmer. SequenceEncoder keeps, for each pixel, the previous
// frame's δ where the evidence for it has not changed: the pixel's neighbourhood in its own
// view, and the neighbourhood of the point it matches in the other view, are the same as in
// the previous frame within the images' noise. Everywhere else (moving objects, what they
// uncover or cover, a moving rig, a scene cut, where nothing matches the previous frame) the
// frame's own estimate stands. A reused δ is the one estimated from the same image content,
// so accuracy is that of the frame it was estimated in.
#pragma once

#include <optional>
#include <vector>

#include "stereocast/encoder.h"

namespace stereocast {

class SequenceEncoder {
 public:
  explicit SequenceEncoder(EncoderOptions options = {});

  // One frame, as encode_frame (same inputs, errors and result), then stabilised against the
  // previous frame when both have the same cameras and sizes. Views with a given δ are used
  // as given. A failed frame leaves the previous one in place.
  Result<std::vector<ReferenceView>> encode(const ViewInput& left,
                                            const std::optional<ViewInput>& right,
                                            EncodeDiagnostics* diagnostics = nullptr);
  // The share of the last frame's pixels (all views) whose δ was kept from the frame before.
  double kept_fraction() const { return kept_fraction_; }
  // Forget the previous frame (a cut the caller knows of).
  void reset() { previous_.clear(); }

 private:
  EncoderOptions options_;
  std::vector<ReferenceView> previous_;
  double kept_fraction_ = 0;
};

// The stabilisation step on its own, for tests: `current` (both views of one frame, as
// encode_frame returns them) takes `previous`'s δ where the test above holds. Returns the
// share of pixels kept. Views whose cameras or sizes differ from `previous` are left alone.
double keep_unchanged_delta(const std::vector<ReferenceView>& previous,
                            std::vector<ReferenceView>& current);

}  // namespace stereocast
