// What stereocast-dec and stereocast-view say about a programme received from a transport
// (spec/containers.md §5): when they joined, which units they showed and lost, and the latency
// from the sender's output to each picture.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "stereocast/container.h"
#include "stereocast/decoder.h"

namespace stereocast::tools {

class LiveReport {
 public:
  // `log` is the input's transport log (null for a .scast file: then only units are counted).
  LiveReport(std::string input, std::shared_ptr<const TransportLog> log);
  // The decoder's current unit has just been shown.
  void shown(const Decoder& decoder);
  // Units the transport or the stream reported damaged, or that never came.
  bool damaged() const;
  // Notes of the transport (a cut file, the sender gone) and a summary line on stderr.
  void print_summary(const char* tool) const;
  // JSON: joined_after_s, shown (indices), lost (indices between the first and last shown),
  // latency_ms (per shown unit), transport counters.
  Status write_json(const std::string& path) const;

 private:
  std::string input_;
  std::shared_ptr<const TransportLog> log_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double joined_after_s_ = -1;
  std::vector<std::uint64_t> shown_;
  std::vector<double> latency_ms_;
};

}  // namespace stereocast::tools
