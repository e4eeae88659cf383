// The input of stereocast-dec and stereocast-view (a stream, standard input or a live
// programme), and what they say about a programme received from a transport
// (spec/containers.md §5): when they joined, which units they showed and lost, and the latency
// from the sender's output to each picture.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "finite_option.h"
#include "stereocast/container.h"
#include "stereocast/decoder.h"
#include "stereocast/stream_file.h"

namespace stereocast::tools {

// What a receiver reads: a stream file, '-' (standard input) or a live programme's URL, and
// for a URL how long to wait for the sender and for its data.
struct InputOptions {
  std::string input;
  double wait_s = 30, idle_s = 5;
};

// Declares the input argument, --wait and --idle on `app`.
void add_input_options(CLI::App& app, InputOptions& options);

// Opens the input; for a URL it first says on stderr that `tool` waits for the programme.
Result<StreamFile> open_input(const InputOptions& options, const char* tool);

// A live input read on a thread of its own, so that an interactive receiver keeps drawing
// while the transport blocks: pump() hands what has arrived to a Decoder fed by push().
class LiveFeed {
 public:
  explicit LiveFeed(StreamFile file);
  // The thread may be blocked in a read (up to the input's idle time): it is left to finish
  // on its own, owning what it uses.
  ~LiveFeed();
  LiveFeed(const LiveFeed&) = delete;
  LiveFeed& operator=(const LiveFeed&) = delete;
  // Pushes the bytes that have arrived into `decoder` (and closes it once the input has
  // ended); false once ended. status() tells why it ended (ok: the programme ended).
  bool pump(Decoder& decoder);
  Status status() const;

 private:
  struct Shared;
  std::shared_ptr<Shared> shared_;
};

class LiveReport {
 public:
  // `log` is the input's transport log (null for a .scast file: then only units are counted).
  LiveReport(std::string input, std::shared_ptr<const TransportLog> log);
  // The decoder's current unit has just been shown.
  void shown(const Decoder& decoder);
  // The last shown unit's latency in ms (-1 unknown), for an overlay.
  double last_latency_ms() const { return latency_ms_.empty() ? -1 : latency_ms_.back(); }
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
  mutable std::mutex dummy_mutex_;  // locked instead of the log's when there is none
};

}  // namespace stereocast::tools
