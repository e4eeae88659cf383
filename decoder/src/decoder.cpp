#include "stereocast/decoder.h"

#include <algorithm>
#include <cassert>
#include <future>
#include <string>
#include <utility>

#include "stereocast/receiver.h"
#include "stereocast/viewing_zone.h"

namespace stereocast {

struct Decoder::State {
  explicit State(DecoderOptions o)
      : options(std::move(o)),
        reader(options.limits, options.start),
        receiver(options.threads, options.synthesis) {}
  ~State() { settle(); }  // the prefetching thread uses the reader and the file

  DecoderOptions options;
  StreamReader reader;
  std::optional<StreamFile> file;
  std::vector<std::uint8_t> piece = std::vector<std::uint8_t>(std::size_t{1} << 16);
  Receiver receiver;
  std::vector<StreamError> errors;  // not yet taken
  std::size_t reader_errors_seen = 0;

  // The current unit and, for advance_to(), the one after it (decoded ahead).
  std::optional<UnitReferences> current, ahead;
  double current_seconds = 0, ahead_seconds = 0;
  std::uint64_t position = 0;
  bool any_unit = false;

  // One timeline across the streams of the input (spec/track.md): a new stream's clock
  // restarts, so its units are shifted to follow the last unit of the one before by the
  // interval between that stream's last two units.
  std::optional<std::uint64_t> stream;
  double shift = 0, last_seconds = 0, last_interval = 0;
  bool first_of_stream = true;

  double on_timeline(std::uint64_t unit_stream, double seconds) {
    if (stream != unit_stream) {
      if (stream) shift = last_seconds + last_interval - seconds;
      stream = unit_stream;
      first_of_stream = true;
    }
    const double t = seconds + shift;
    if (!first_of_stream) last_interval = t - last_seconds;
    first_of_stream = false;
    last_seconds = t;
    return t;
  }

  std::optional<DisplaySetup> display;
  std::optional<Placement> placement;  // chosen once

  void collect_reader_errors(std::vector<StreamError>& out) {
    const std::vector<StreamError>& all = reader.errors();
    for (; reader_errors_seen < all.size(); ++reader_errors_seen)
      out.push_back(all[reader_errors_seen]);
  }

  using Next = Result<std::optional<std::pair<UnitReferences, double>>>;

  // The next decodable unit from the input, prepared for warping, or nothing at the end (or
  // when pushed input needs more bytes); the damage met on the way goes to `met`.
  Next decode_next(std::vector<StreamError>& met) {
    while (true) {
      std::optional<DecodedUnit> unit = reader.next();
      collect_reader_errors(met);
      if (unit) {
        const TimeBase time_base = reader.header() ? reader.header()->time_base : TimeBase{};
        const double seconds =
            on_timeline(unit->info.stream, time_base.seconds(unit->unit.timestamp));
        const std::uint64_t offset = unit->info.offset;
        Result<UnitReferences> refs =
            prepare_references(std::move(unit->unit), options.compensate_exposure);
        if (!refs.ok()) {
          // Planes that do not fit their views cost the unit, as any other damage.
          met.push_back({StreamErrorId::kInvalidField, offset, refs.status().message()});
          continue;
        }
        return std::optional<std::pair<UnitReferences, double>>(
            std::pair{std::move(refs).value(), seconds});
      }
      if (reader.done() || !file) return std::optional<std::pair<UnitReferences, double>>();
      STEREOCAST_ASSIGN_OR_RETURN(const std::size_t got, file->read(piece));
      if (got == 0 && file->at_end())
        reader.close();
      else
        reader.push({piece.data(), got});
    }
  }

  // Prefetching. With two threads or more, the unit after the current one is decoded and
  // prepared on a thread of its own while the caller renders the current one: the two use
  // different cores (the HEVC pictures and the exposure fit against the warps) where one after
  // the other left one core idle. The thread has the reader, the file and the timeline to
  // itself until settle() has joined it; every call that touches them settles first. Its
  // damage joins `errors` when it is settled, in stream order as before.
  struct Prefetch {
    Next next;
    std::vector<StreamError> met;
  };
  std::future<Prefetch> pending;
  std::optional<Next> settled;  // pending's unit (or failure) once joined

  void start_prefetch() {
    if (options.threads < 2 || pending.valid() || settled) return;
    pending = std::async(std::launch::async, [this] {
      Prefetch p{Next(std::nullopt), {}};
      p.next = decode_next(p.met);
      return p;
    });
  }

  void settle() {
    if (!pending.valid()) return;
    Prefetch p = pending.get();
    errors.insert(errors.end(), p.met.begin(), p.met.end());
    settled = std::move(p.next);
  }

  // The next unit: the one prefetched if there is one, else decoded now. A prefetch that found
  // "nothing yet" may be out of date (bytes pushed since), so that is asked again.
  Next take_next() {
    settle();
    if (settled) {
      Next next = std::move(*settled);
      settled.reset();
      if (!next.ok() || next->has_value()) return next;
    }
    return decode_next(errors);
  }

  void make_current(UnitReferences refs, double seconds) {
    if (any_unit) ++position;
    any_unit = true;
    std::optional<UnitReferences> previous = std::exchange(current, std::move(refs));
    current_seconds = seconds;
    std::vector<const Reference*> pointers;
    for (const Reference& r : current->references) pointers.push_back(&r);
    receiver.set_references(pointers);
    receiver.set_exposure(current->exposure);
    // The unit before is no longer rendered: its planes go back to the reader for the next.
    if (previous)
      for (Reference& r : previous->references) {
        Reference::Planes planes = std::move(r).release();
        reader.recycle(std::move(planes.colour));
        reader.recycle(std::move(planes.delta));
      }
    start_prefetch();
  }
};

Decoder::Decoder(DecoderOptions options) : state_(std::make_unique<State>(std::move(options))) {}
Decoder::~Decoder() = default;
Decoder::Decoder(Decoder&&) noexcept = default;
Decoder& Decoder::operator=(Decoder&&) noexcept = default;

void Decoder::read_from(StreamFile file) {
  state_->settle();
  state_->file.emplace(std::move(file));
}
void Decoder::push(std::span<const std::uint8_t> bytes) {
  state_->settle();
  state_->reader.push(bytes);
}
void Decoder::close() {
  state_->settle();
  state_->reader.close();
}

Result<bool> Decoder::next_unit() {
  State& s = *state_;
  if (s.ahead) {
    s.make_current(std::move(*s.ahead), s.ahead_seconds);
    s.ahead.reset();
    return true;
  }
  STEREOCAST_ASSIGN_OR_RETURN(auto next, s.take_next());
  if (!next) return false;
  s.make_current(std::move(next->first), next->second);
  return true;
}

Result<bool> Decoder::advance_to(double seconds) {
  State& s = *state_;
  if (!s.current) {
    STEREOCAST_ASSIGN_OR_RETURN(const bool first, next_unit());
    if (!first) return false;
  }
  while (true) {
    if (!s.ahead) {
      STEREOCAST_ASSIGN_OR_RETURN(auto next, s.take_next());
      if (!next) return true;
      s.ahead = std::move(next->first);
      s.ahead_seconds = next->second;
    }
    if (s.ahead_seconds > seconds) return true;
    STEREOCAST_ASSIGN_OR_RETURN(const bool moved, next_unit());
    assert(moved);
    (void)moved;
  }
}

bool Decoder::done() const {
  State& s = *state_;
  s.settle();
  const bool unit_waiting = s.ahead || (s.settled && (!s.settled->ok() || s.settled->value()));
  return !unit_waiting && s.reader.done();
}

std::vector<StreamError> Decoder::take_errors() { return std::exchange(state_->errors, {}); }

bool Decoder::has_unit() const { return state_->current.has_value(); }
const UnitReferences& Decoder::unit() const { return *state_->current; }
std::uint64_t Decoder::unit_position() const { return state_->position; }
double Decoder::unit_seconds() const { return state_->current_seconds; }
int Decoder::threads() const { return state_->receiver.threads(); }

Result<Decoder> Decoder::of_whole_stream(std::span<const std::uint8_t> bytes,
                                         DecoderOptions options) {
  Decoder decoder(std::move(options));
  decoder.push(bytes);
  decoder.close();
  STEREOCAST_ASSIGN_OR_RETURN(const bool unit, decoder.next_unit());
  if (const std::vector<StreamError> errors = decoder.take_errors(); !errors.empty())
    return Status(ErrorCode::kCorruptStream, "the stream is damaged at byte " +
                                                 std::to_string(errors.front().offset) + ": " +
                                                 errors.front().message);
  if (!unit) return Status(ErrorCode::kCorruptStream, "the stream has no unit");
  return decoder;
}

void Decoder::render(std::span<const View> desired, std::span<WarpedImage> out) {
  assert(has_unit());
  state_->receiver.render(desired, out);
}

void Decoder::set_display(const DisplaySetup& setup) {
  state_->display = setup;
  state_->placement.reset();
}

Result<Placement> Decoder::placement() {
  State& s = *state_;
  if (s.placement) return *s.placement;
  if (!s.display) return Status(ErrorCode::kInvalidArgument, "no display set");
  if (s.display->placement) return *(s.placement = s.display->placement);
  if (!s.current) return Status(ErrorCode::kInvalidArgument, "no access unit decoded yet");
  if (s.current->placement) return *(s.placement = s.current->placement);
  const Reference& view0 = s.current->references.front();
  std::vector<Vec3> centres;
  for (const Reference& r : s.current->references) centres.push_back(r.view().C());
  STEREOCAST_ASSIGN_OR_RETURN(const Placement p, default_placement(s.display->display, view0.view(),
                                                                   view0.delta(), centres));
  return *(s.placement = p);
}

std::vector<Status> Decoder::render_eyes(std::span<const Pose> poses, std::span<StereoFrame> out) {
  assert(poses.size() == out.size());
  State& s = *state_;
  std::vector<Status> result(poses.size());
  const Result<Placement> placed = placement();
  if (!placed.ok() || !s.current) {
    const Status why =
        placed.ok() ? Status(ErrorCode::kInvalidArgument, "no access unit") : placed.status();
    std::fill(result.begin(), result.end(), why);
    return result;
  }
  // Every renderable eye becomes one task of one Receiver::render call.
  std::vector<View> views;
  std::vector<WarpedImage*> targets;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EyePair eyes = eyes_for_pose(s.display->display, poses[i]);
    if (s.options.zone_easing && s.current->zone)
      eyes = ease_eyes(eyes, *s.current->zone, *placed, s.display->display.viewer().ipd_m);
    const Result<View> left = s.display->display.eye_view(eyes.left);
    const Result<View> right = s.display->display.eye_view(eyes.right);
    if (!left.ok() || !right.ok()) {
      result[i] = left.ok() ? right.status() : left.status();
      continue;
    }
    views.push_back(placed->view_to_scene(*left));
    views.push_back(placed->view_to_scene(*right));
    targets.push_back(&out[i].left);
    targets.push_back(&out[i].right);
  }
  std::vector<WarpedImage> images(targets.size());
  for (std::size_t i = 0; i < targets.size(); ++i) images[i] = std::move(*targets[i]);
  s.receiver.render(views, images);
  for (std::size_t i = 0; i < targets.size(); ++i) *targets[i] = std::move(images[i]);
  return result;
}

}  // namespace stereocast
