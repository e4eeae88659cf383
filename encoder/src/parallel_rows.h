// Deterministic row parallelism: [0, count) is cut into `threads` contiguous chunks fixed by
// the count alone, and each index is processed exactly once by a function that writes only
// its own outputs, so results never depend on the thread count or on scheduling.
#pragma once

#include <algorithm>
#include <thread>
#include <vector>

namespace stereocast::encoder_internal {

// 0 means every hardware thread; the result is at least 1.
inline int resolve_thread_count(int requested) {
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Calls body(begin, end) on disjoint chunks covering [0, count).
template <typename Body>
void parallel_chunks(int threads, int count, const Body& body) {
  const int workers = std::clamp(threads, 1, std::max(1, count));
  if (workers == 1) {
    body(0, count);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (int w = 1; w < workers; ++w) {
    const int begin = static_cast<int>(static_cast<long long>(count) * w / workers);
    const int end = static_cast<int>(static_cast<long long>(count) * (w + 1) / workers);
    pool.emplace_back([&body, begin, end] { body(begin, end); });
  }
  body(0, static_cast<int>(static_cast<long long>(count) / workers));
  for (std::thread& t : pool) t.join();
}

template <typename RowBody>
void parallel_rows(int threads, int rows, const RowBody& row_body) {
  parallel_chunks(threads, rows, [&row_body](int begin, int end) {
    for (int y = begin; y < end; ++y) row_body(y);
  });
}

}  // namespace stereocast::encoder_internal
