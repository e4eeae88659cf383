// The receiver: serves any number of viewers from one decoded access unit.
//
// The paper's broadcast sends one stream; every receiver renders its own viewers' eyes from
// it. A Receiver borrows the access unit's references (never copies them) and synthesises
// each requested eye view from all of them (synthesize_view: nearest reference first, the
// others composited, holes filled), spreading the views over its threads. Each view is one
// task with its own output, so the images are the same for any number of threads.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "stereocast/composite.h"
#include "stereocast/warp.h"

namespace stereocast {

class Receiver {
 public:
  // `threads` >= 1 (the calling thread counts as one; clamped to at least 1). `options`
  // say how each view is synthesised (synthesize_view).
  explicit Receiver(int threads = 1, const SynthesisOptions& options = {});
  ~Receiver();
  Receiver(const Receiver&) = delete;
  Receiver& operator=(const Receiver&) = delete;

  int threads() const;

  // The current access unit's references. They are borrowed: they must stay alive and
  // unchanged until the next set_references() or the Receiver's end.
  void set_references(std::span<const Reference* const> references);
  // Their exposure corrections (UnitReferences::exposure, in the same order; empty: none),
  // which replace SynthesisOptions::exposure from the next render() on.
  void set_exposure(std::vector<ExposureCorrection> exposure);

  // Synthesises out[i] for desired[i] (e.g. the left and right eye of each viewer); the
  // spans have one size (asserted). `out` keeps its storage from call to call, as does the
  // per-thread scratch: after the first frame of a size nothing is allocated.
  void render(std::span<const View> desired, std::span<WarpedImage> out);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace stereocast
