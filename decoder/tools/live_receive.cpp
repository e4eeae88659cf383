#include "live_receive.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

namespace stereocast::tools {
namespace {

std::vector<std::uint64_t> missing_between(const std::vector<std::uint64_t>& shown) {
  std::vector<std::uint64_t> lost;
  for (std::size_t i = 1; i < shown.size(); ++i)
    for (std::uint64_t k = shown[i - 1] + 1; k < shown[i]; ++k) lost.push_back(k);
  return lost;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

void add_input_options(CLI::App& app, InputOptions& options) {
  app.add_option("input", options.input,
                 "Stream (.scast, or .ts, .mkv, .mp4 carrying one), '-' for standard input, or a "
                 "live programme's URL (udp://HOST:PORT, rtp://, srt://)")
      ->required();
  app.add_option("--wait", options.wait_s, "URL: seconds to wait for the sender before giving up")
      ->check(finite_in(0.1, 86400))
      ->capture_default_str();
  app.add_option("--idle", options.idle_s,
                 "URL: seconds without data after which the programme has ended")
      ->check(finite_in(0.1, 86400))
      ->capture_default_str();
}

Result<StreamFile> open_input(const InputOptions& options, const char* tool) {
  ContainerReadOptions read_options;
  read_options.wait_seconds = options.wait_s;
  read_options.idle_seconds = options.idle_s;
  if (is_url(options.input))
    std::cerr << tool << ": waiting for the programme on " << options.input << " (up to "
              << options.wait_s << " s)\n";
  return StreamFile::open(options.input, read_options);
}

struct LiveFeed::Shared {
  std::mutex mutex;
  std::vector<std::uint8_t> bytes;
  bool ended = false, closed = false;
  Status status;
};

LiveFeed::LiveFeed(StreamFile file) : shared_(std::make_shared<Shared>()) {
  std::thread([shared = shared_, file = std::move(file)]() mutable {
    std::vector<std::uint8_t> piece(1 << 16);
    while (true) {
      const Result<std::size_t> got = file.read(piece);
      std::lock_guard lock(shared->mutex);
      if (!got.ok() || (*got == 0 && file.at_end())) {
        shared->ended = true;
        if (!got.ok()) shared->status = got.status();
        return;
      }
      shared->bytes.insert(shared->bytes.end(), piece.begin(),
                           piece.begin() + std::ptrdiff_t(*got));
      if (shared.use_count() == 1) return;  // nobody listens any more
    }
  }).detach();
}

LiveFeed::~LiveFeed() = default;

bool LiveFeed::pump(Decoder& decoder) {
  std::lock_guard lock(shared_->mutex);
  if (!shared_->bytes.empty()) decoder.push(shared_->bytes);
  shared_->bytes.clear();
  if (shared_->ended && !shared_->closed) {
    decoder.close();
    shared_->closed = true;
  }
  return !shared_->ended;
}

Status LiveFeed::status() const {
  std::lock_guard lock(shared_->mutex);
  return shared_->status;
}

LiveReport::LiveReport(std::string input, std::shared_ptr<const TransportLog> log)
    : input_(std::move(input)), log_(std::move(log)) {}

void LiveReport::shown(const Decoder& decoder) {
  const std::uint64_t index = decoder.unit().index;
  if (joined_after_s_ < 0)
    joined_after_s_ =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  shown_.push_back(index);
  if (!log_) return;
  if (const std::optional<TransportLog::Unit> u = log_->find(index); u && u->sent_us > 0)
    latency_ms_.push_back(double(std::int64_t(wall_clock_us() - u->sent_us)) / 1000);
}

bool LiveReport::damaged() const {
  if (!missing_between(shown_).empty()) return true;
  if (!log_) return false;
  std::lock_guard lock(log_->mutex);
  return log_ && (log_->records_lost > 0 || log_->pictures_lost > 0 ||
                  log_->continuity_errors > 0 || log_->resync_bytes > 0 ||
                  std::any_of(log_->notes.begin(), log_->notes.end(), [](const std::string& n) {
                    return n.find("cut inside") != std::string::npos;
                  }));
}

void LiveReport::print_summary(const char* tool) const {
  if (!log_) return;
  std::lock_guard lock(log_->mutex);
  for (const std::string& note : log_->notes) std::cerr << tool << ": " << note << '\n';
  if (!is_url(input_)) return;  // a file's sending times are its muxing's, long past
  const std::vector<std::uint64_t> lost = missing_between(shown_);
  std::fprintf(stderr,
               "%s: %s: %zu units shown (%s), %zu lost between them; transport: %llu records "
               "and %llu pictures lost, %llu continuity errors",
               tool, input_.c_str(), shown_.size(),
               shown_.empty() ? "none"
                              : ("from unit " + std::to_string(shown_.front()) + ", joined after " +
                                 std::to_string(joined_after_s_).substr(0, 5) + " s")
                                    .c_str(),
               lost.size(), static_cast<unsigned long long>(log_->records_lost),
               static_cast<unsigned long long>(log_->pictures_lost),
               static_cast<unsigned long long>(log_->continuity_errors));
  if (!latency_ms_.empty())
    std::fprintf(stderr, "; latency from the sender's output %.1f ms median, %.1f ms worst",
                 median(latency_ms_), *std::max_element(latency_ms_.begin(), latency_ms_.end()));
  std::fprintf(stderr, "\n");
}

Status LiveReport::write_json(const std::string& path) const {
  nlohmann::json j;
  j["input"] = input_;
  j["joined_after_s"] = joined_after_s_;
  j["shown"] = shown_;
  j["lost"] = missing_between(shown_);
  j["latency_ms"] = latency_ms_;
  std::lock_guard lock(log_ ? log_->mutex : dummy_mutex_);
  if (log_)
    j["transport"] = {{"records_lost", log_->records_lost},
                      {"pictures_lost", log_->pictures_lost},
                      {"continuity_errors", log_->continuity_errors},
                      {"resync_bytes", log_->resync_bytes},
                      {"notes", log_->notes}};
  std::ofstream out(path);
  out << j.dump(1) << '\n';
  out.close();
  if (!out) return Status(ErrorCode::kIoError, "cannot write " + path);
  return Status::Ok();
}

}  // namespace stereocast::tools
