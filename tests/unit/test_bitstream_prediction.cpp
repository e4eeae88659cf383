// The lossless predictors' fast reconstruction against their definition (spec §6.2).
#include <gtest/gtest.h>

#include <random>

#include "prediction.h"

namespace stereocast::bitstream_internal {
namespace {

// spec §6.2 written as the spec states it.
int med_definition(int a, int b, int c) {
  if (c >= std::max(a, b)) return std::min(a, b);
  if (c <= std::min(a, b)) return std::max(a, b);
  return a + b - c;
}

TEST(BitstreamPrediction, BranchlessMedEqualsTheDefinitionForAllBytes) {
  for (int a = 0; a < 256; ++a)
    for (int b = 0; b < 256; ++b)
      for (int c = 0; c < 256; ++c)
        ASSERT_EQ(med<std::uint8_t>(std::uint8_t(a), std::uint8_t(b), std::uint8_t(c)),
                  med_definition(a, b, c));
}

template <typename T, int N>
void check_reconstruction(std::size_t w, std::size_t h, Predictor p, std::mt19937& rng) {
  std::vector<T> residual(N * w * h);
  // Residuals biased to the edges of the range, where wrap-around would show.
  for (T& r : residual) {
    const unsigned k = rng() % 4;
    r = k == 0 ? T(0) : k == 1 ? T(~T(0)) : T(rng());
  }
  std::vector<T> fast = residual;
  reconstruct_planes<T, N>(fast.data(), w * h, w, h, p);
  for (int k = 0; k < N; ++k) {
    const T* s = fast.data() + k * w * h;
    const T* r = residual.data() + k * w * h;
    for (std::size_t y = 0; y < h; ++y)
      for (std::size_t x = 0; x < w; ++x)
        ASSERT_EQ(s[y * w + x], T(r[y * w + x] + predict<T>(p, s, w, x, y)))
            << "plane " << k << " at " << x << "," << y;
  }
}

TEST(BitstreamPrediction, FastReconstructionEqualsPredictionPlusResidual) {
  std::mt19937 rng(7);
  for (Predictor p : {Predictor::kNone, Predictor::kLeft, Predictor::kMed})
    for (auto [w, h] :
         {std::pair<std::size_t, std::size_t>{1, 1}, {1, 9}, {9, 1}, {17, 13}, {64, 3}}) {
      check_reconstruction<std::uint8_t, 3>(w, h, p, rng);
      check_reconstruction<std::uint16_t, 1>(w, h, p, rng);
    }
}

TEST(BitstreamPrediction, ResidualsInvertReconstructionAndSkipUnknownSamples) {
  std::mt19937 rng(9);
  const std::size_t w = 23, h = 11;
  std::vector<std::uint16_t> samples(w * h), residual(w * h);
  std::vector<std::uint8_t> skip(w * h);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    samples[i] = std::uint16_t(rng());
    skip[i] = rng() % 5 == 0;
  }
  std::vector<std::uint16_t> coded = samples;
  residual_plane<std::uint16_t>(coded.data(), skip.data(), w, h, Predictor::kMed, residual.data());
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (skip[i]) {
      EXPECT_EQ(residual[i], 0);
    }
  reconstruct_plane<std::uint16_t>(residual.data(), w, h, Predictor::kMed);
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (!skip[i]) {
      EXPECT_EQ(residual[i], samples[i]) << i;
    }
}

}  // namespace
}  // namespace stereocast::bitstream_internal
