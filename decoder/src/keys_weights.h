// Keys' cubic convolution weights (a = −0.5) in single precision, for taps −1, 0, 1, 2 from
// floor(t), t ∈ [0, 1): written once for a float and for GCC's vector types (__m256, __m512,
// whose arithmetic operators work lane by lane, scalars broadcast), so that the per-pixel
// read-back and its eight- and sixteen-pixel copies compute the same weights, operation for
// operation (their files are compiled with -ffp-contract=off: no multiply-add is fused).
// Internal to the decoder's fast read-back.
#pragma once

namespace stereocast::detail::fast {

template <typename V>
[[gnu::always_inline]] inline void keys_weights(V t, V (&w)[4]) {
  const V s = 1.0f + t, r = 2.0f - t, q = 1.0f - t;
  w[0] = ((-0.5f * s + 2.5f) * s - 4.0f) * s + 2.0f;
  w[1] = (1.5f * t - 2.5f) * t * t + 1.0f;
  w[2] = (1.5f * q - 2.5f) * q * q + 1.0f;
  w[3] = ((-0.5f * r + 2.5f) * r - 4.0f) * r + 2.0f;
}

}  // namespace stereocast::detail::fast
