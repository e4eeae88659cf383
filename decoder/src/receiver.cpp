#include "stereocast/receiver.h"

#include <algorithm>
#include <cassert>

#include "task_pool.h"

namespace stereocast {

struct Receiver::State {
  State(int threads, const SynthesisOptions& o)
      : pool(std::max(1, threads)), options(o), scratch(static_cast<std::size_t>(pool.threads())) {}
  detail::TaskPool pool;
  SynthesisOptions options;
  std::vector<const Reference*> references;
  std::vector<SynthesisScratch> scratch;  // one per thread: a task borrows its thread's
};

Receiver::Receiver(int threads, const SynthesisOptions& options)
    : state_(std::make_unique<State>(threads, options)) {}

Receiver::~Receiver() = default;

int Receiver::threads() const { return state_->pool.threads(); }

void Receiver::set_references(std::span<const Reference* const> references) {
  state_->references.assign(references.begin(), references.end());
}

void Receiver::set_exposure(std::vector<ExposureCorrection> exposure) {
  state_->options.exposure = std::move(exposure);
}

void Receiver::render(std::span<const View> desired, std::span<WarpedImage> out) {
  assert(desired.size() == out.size());
  State& s = *state_;
  s.pool.run(static_cast<int>(desired.size()), [&](int view, int thread) {
    synthesize_view(s.references, desired[view], s.options, out[view], s.scratch[thread]);
  });
}

}  // namespace stereocast
