// Reading one 1920x1080 view (parse, CRC, decode texture and δ), for each plane coding.
// The content is the procedural conformance scene at full HD: textured, with a slanted δ
// floor, a nearer box and unknown samples.
#include <benchmark/benchmark.h>

#include "conformance_scene.h"
#include "stereocast/bitstream.h"

namespace {

using namespace stereocast;

std::vector<std::uint8_t> full_hd_stream(TextureCoding coding, Predictor predictor) {
  StreamOptions o;
  o.texture = coding;
  o.texture_predictor = o.delta_predictor = predictor;
  StreamWriter w(o);
  AccessUnit unit = conformance::make_unit(1920, 1080, 1, 0, 0);
  if (!w.add(unit).ok()) std::abort();
  return w.finish();
}

void read_view(benchmark::State& state, TextureCoding coding, Predictor predictor) {
  const std::vector<std::uint8_t> bytes = full_hd_stream(coding, predictor);
  for (auto _ : state) {
    Result<DecodedStream> s = read_stream(bytes);
    if (!s.ok() || s->units.size() != 1) state.SkipWithError("decode failed");
    benchmark::DoNotOptimize(s);
  }
  state.counters["stream_bytes"] = double(bytes.size());
  state.SetBytesProcessed(std::int64_t(state.iterations()) * 1920 * 1080 * 7);  // RGB + f32 δ
}

void BM_ReadView_LosslessMed(benchmark::State& s) {
  read_view(s, TextureCoding::kLossless, Predictor::kMed);
}
void BM_ReadView_LosslessLeft(benchmark::State& s) {
  read_view(s, TextureCoding::kLossless, Predictor::kLeft);
}
void BM_ReadView_LosslessNone(benchmark::State& s) {
  read_view(s, TextureCoding::kLossless, Predictor::kNone);
}
void BM_ReadView_Jpeg(benchmark::State& s) { read_view(s, TextureCoding::kJpeg, Predictor::kMed); }

}  // namespace

BENCHMARK(BM_ReadView_LosslessMed)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadView_LosslessLeft)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadView_LosslessNone)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadView_Jpeg)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
