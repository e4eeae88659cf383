#include "enc_inputs.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "stereocast/image_io.h"
#include "stereocast/input_file.h"
#include "stereocast/rig_file.h"

namespace stereocast::enc_tool {

namespace {

Result<std::optional<FramePattern>> parse_optional(const char* flag, const std::string& text) {
  if (text.empty()) return std::optional<FramePattern>();
  Result<FramePattern> pattern = FramePattern::parse(text);
  if (!pattern.ok())
    return Status(ErrorCode::kInvalidArgument,
                  std::string(flag) + ": " + pattern.status().message());
  return std::optional<FramePattern>(std::move(pattern).value());
}

Result<std::optional<DeltaMap>> read_known(const InputSpec& spec, const KnownMapSource& source,
                                           const View& view, double baseline,
                                           const std::string& path) {
  using Kind = KnownMapSource::Kind;
  if (source.kind == Kind::kNone) return std::optional<DeltaMap>();
  Result<DeltaMap> delta = Status(ErrorCode::kInvalidArgument, "unreachable");
  if (source.kind == Kind::kDelta) {
    delta = read_delta(path);
  } else {
    Result<Plane<float>> raw = read_scalar_map(path);
    if (!raw.ok())
      delta = raw.status();
    else if (source.kind == Kind::kDepth)
      delta = delta_from_depth_map(view, *raw);
    else
      delta = delta_from_disparity_map(view, *raw, baseline, spec.disparity_scale,
                                       spec.disparity_unknown);
  }
  if (!delta.ok()) return Status(delta.status().code(), path + ": " + delta.status().message());
  if (delta->width() != view.width() || delta->height() != view.height())
    return Status(ErrorCode::kSizeMismatch, path + " does not have its view's size");
  return std::optional<DeltaMap>(std::move(delta).value());
}

std::string size_text(const PictureSource& s) {
  return std::to_string(s.width()) + "x" + std::to_string(s.height());
}

std::string count_text(std::int64_t frames) {
  return frames < 0 ? "an unknown number of" : std::to_string(frames);
}

// Left and right must be one recording: same size, same rate, same length (or a --frames
// range both hold).
Status check_same_recording(const PictureSource& l, const PictureSource& r,
                            std::int64_t last_needed) {
  if (l.width() != r.width() || l.height() != r.height())
    return Status(ErrorCode::kSizeMismatch, "--left " + l.name() + " is " + size_text(l) +
                                                " but --right " + r.name() + " is " + size_text(r));
  const std::int64_t a = std::int64_t(l.rate_numerator()) * r.rate_denominator();
  const std::int64_t b = std::int64_t(r.rate_numerator()) * l.rate_denominator();
  if (l.rate_numerator() > 0 && r.rate_numerator() > 0 && a != b)
    return Status(ErrorCode::kSizeMismatch,
                  "--left " + l.name() + " runs at " + std::to_string(l.rate_numerator()) + "/" +
                      std::to_string(l.rate_denominator()) + " frames/s but --right " + r.name() +
                      " at " + std::to_string(r.rate_numerator()) + "/" +
                      std::to_string(r.rate_denominator()));
  const std::int64_t fl = l.frame_count(), fr = r.frame_count();
  if (fl >= 0 && fr >= 0 && fl != fr && (last_needed < 0 || last_needed > std::min(fl, fr)))
    return Status(ErrorCode::kSizeMismatch,
                  "--left " + l.name() + " has " + std::to_string(fl) + " frames but --right " +
                      r.name() + " has " + std::to_string(fr) +
                      " (give --start and --frames within the first " +
                      std::to_string(std::min(fl, fr)) + " to take the common part)");
  return Status::Ok();
}

// 1/90000 s ticks of a time in nanoseconds, rounded, without overflowing (ns·9 would).
std::int64_t ticks_of_ns(std::int64_t ns) {
  const std::int64_t whole = ns / 100000, rest = ns % 100000;
  return whole * 9 + (rest * 9 + (rest >= 0 ? 50000 : -50000)) / 100000;
}

}  // namespace

Result<std::vector<std::optional<std::int64_t>>> read_timestamps(const std::string& path) {
  STEREOCAST_ASSIGN_OR_RETURN(const std::string text,
                              read_text_file(path, "timestamps file", kMaxTextFileBytes));
  std::vector<std::optional<std::int64_t>> times;
  std::size_t begin = 0;
  std::optional<std::int64_t> previous;
  for (int line = 1; begin < text.size(); ++line) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string_view row(text.data() + begin, end - begin);
    begin = end + 1;
    if (!row.empty() && row.back() == '\r') row.remove_suffix(1);
    if (row.empty()) continue;
    const auto fail = [&](const std::string& what) {
      return Status(ErrorCode::kParseError, path + ": line " + std::to_string(line) + ": " + what);
    };
    const std::size_t comma = row.find(',');
    std::int64_t frame = 0, ns = 0;
    const auto number = [](std::string_view field, std::int64_t& out) {
      while (!field.empty() && field.front() == ' ') field.remove_prefix(1);
      while (!field.empty() && field.back() == ' ') field.remove_suffix(1);
      const auto [ptr, error] = std::from_chars(field.data(), field.data() + field.size(), out);
      return error == std::errc() && ptr == field.data() + field.size() && !field.empty();
    };
    const bool parsed = comma != std::string_view::npos && number(row.substr(0, comma), frame) &&
                        number(row.substr(comma + 1), ns);
    if (!parsed) {
      if (line == 1 && times.empty()) continue;  // the header
      return fail("expected frame,timestamp_ns (two integers), got \"" + std::string(row) + "\"");
    }
    // Within the frames one could ever encode (limits the table, whatever the file says).
    if (frame < 0 || frame > (std::int64_t{1} << 24))
      return fail("frame " + std::to_string(frame) + " is not a frame index 0..16777216");
    if (previous && ns <= *previous)
      return fail("timestamp " + std::to_string(ns) + " is not after the one before (" +
                  std::to_string(*previous) + "): the times must increase");
    previous = ns;
    if (std::size_t(frame) >= times.size()) times.resize(std::size_t(frame) + 1);
    if (times[std::size_t(frame)]) return fail("frame " + std::to_string(frame) + " twice");
    times[std::size_t(frame)] = ns;
  }
  if (!previous) return Status(ErrorCode::kParseError, path + ": no timestamps");
  return times;
}

Result<FrameReader> FrameReader::open(const InputSpec& spec) {
  FrameReader reader;
  reader.spec_ = spec;
  const std::int64_t last_needed = spec.frames ? spec.start + *spec.frames : -1;
  if (!spec.frame_packed.empty()) {
    STEREOCAST_ASSIGN_OR_RETURN(reader.left_,
                                PictureSource::open(spec.frame_packed, "--frame-packed"));
    STEREOCAST_RETURN_IF_ERROR(unpacked_size(spec.packing, reader.left_->width(),
                                             reader.left_->height(), spec.frame_packed,
                                             reader.view_width_, reader.view_height_));
    reader.pair_ = true;
  } else {
    STEREOCAST_ASSIGN_OR_RETURN(reader.left_, PictureSource::open(spec.left, "--left"));
    reader.view_width_ = reader.left_->width(), reader.view_height_ = reader.left_->height();
    if (!spec.right.empty()) {
      STEREOCAST_ASSIGN_OR_RETURN(reader.right_, PictureSource::open(spec.right, "--right"));
      STEREOCAST_RETURN_IF_ERROR(check_same_recording(*reader.left_, *reader.right_, last_needed));
      reader.pair_ = true;
    }
  }
  const PictureSource& left = *reader.left_;
  reader.sequence_ = left.video() || left.frame_count() > 1;
  STEREOCAST_ASSIGN_OR_RETURN(reader.known_left_,
                              parse_optional("the left map", spec.known_left.path));
  STEREOCAST_ASSIGN_OR_RETURN(reader.known_right_,
                              parse_optional("the right map", spec.known_right.path));
  if (!spec.timestamps.empty()) {
    if (left.video())
      return Status(ErrorCode::kInvalidArgument,
                    "--timestamps is for image sequences: " + left.name() +
                        " is a video and carries its own");
    STEREOCAST_ASSIGN_OR_RETURN(reader.timestamp_ns_, read_timestamps(spec.timestamps));
  }
  std::int64_t count = left.frame_count();
  if (reader.right_ && reader.right_->frame_count() >= 0)
    count =
        count < 0 ? reader.right_->frame_count() : std::min(count, reader.right_->frame_count());
  if (count >= 0 && spec.start >= count)
    return Status(ErrorCode::kInvalidArgument, "--start " + std::to_string(spec.start) +
                                                   ": the input has " + std::to_string(count) +
                                                   " frames (--start counts from 0)");
  if (count >= 0) reader.total_ = count - spec.start;
  if (spec.frames)
    reader.total_ = reader.total_ < 0 ? *spec.frames : std::min(reader.total_, *spec.frames);
  // Frames before --start: skipped unread where the input allows (image files).
  for (PictureSource* source : {reader.left_.get(), reader.right_.get()}) {
    if (!source || spec.start == 0) continue;
    STEREOCAST_ASSIGN_OR_RETURN(const bool more, source->skip(spec.start));
    if (!more)
      return Status(ErrorCode::kInvalidArgument, "--start " + std::to_string(spec.start) + ": " +
                                                     source->name() + " has only " +
                                                     count_text(source->frame_count()) + " frames");
  }
  return reader;
}

double FrameReader::frame_rate() const {
  if (left_->video() && left_->rate_numerator() > 0)
    return double(left_->rate_numerator()) / left_->rate_denominator();
  // --timestamps: the mean rate over the frames taken, from the first to the last time the
  // file gives for them (the rate control spends rate × duration on those frames; --fps is
  // for sequences without times).
  const std::int64_t known = std::int64_t(timestamp_ns_.size());
  const std::int64_t end = total_ < 0 ? known : std::min(known, spec_.start + total_);
  std::optional<std::pair<std::int64_t, std::int64_t>> first, last;  // (frame, ns)
  for (std::int64_t i = spec_.start; i < end; ++i)
    if (const auto& t = timestamp_ns_[std::size_t(i)]) (first ? last : first) = std::pair{i, *t};
  if (first && last && last->second > first->second)
    return double(last->first - first->first) * 1e9 / double(last->second - first->second);
  return spec_.fps;
}

std::vector<std::string> FrameReader::files() const {
  const std::int64_t count = total_ < 0 ? 1 : total_;
  std::vector<std::string> out = left_->files(spec_.start, count);
  if (right_)
    for (std::string& f : right_->files(spec_.start, count)) out.push_back(std::move(f));
  const std::int64_t number0 = left_->first_number() + spec_.start;
  for (const auto* p : {&known_left_, &known_right_})
    if (*p)
      for (std::int64_t i = 0; i < count; ++i) out.push_back((*p)->path(number0 + i));
  for (const std::string* f : {&spec_.rig, &spec_.timestamps})
    if (!f->empty()) out.push_back(*f);
  return out;
}

Result<Cameras> load_cameras(const InputSpec& spec, int width, int height, bool pair) {
  if (spec.rig.empty()) {
    Cameras cameras{default_left_camera(width, height), std::nullopt, 1.0, false, {}, {}};
    if (pair) cameras.right = default_right_camera(width, height);
    return cameras;
  }
  STEREOCAST_ASSIGN_OR_RETURN(const std::vector<RigCamera> rig, read_rig_file(spec.rig));
  if (rig.size() < (pair ? 2u : 1u))
    return Status(ErrorCode::kInvalidArgument, spec.rig + " has " + std::to_string(rig.size()) +
                                                   " camera(s); the pair needs two");
  // The stream carries the ideal cameras; the lenses stay here, to undo them frame by frame.
  STEREOCAST_ASSIGN_OR_RETURN(Undistorter left_lens, Undistorter::make(rig[0]));
  Cameras cameras{left_lens.camera(), std::nullopt, 1.0, true, std::move(left_lens), {}};
  if (pair) {
    STEREOCAST_ASSIGN_OR_RETURN(Undistorter right_lens, Undistorter::make(rig[1]));
    cameras.right = right_lens.camera();
    cameras.right_lens = std::move(right_lens);
  }
  if (rig.size() >= 2) cameras.baseline = norm(rig[1].view.C() - rig[0].view.C());
  // A pair needs a baseline: δ's quantisation and every disparity are relative to it.
  if (pair && !(cameras.baseline > 0))
    return Status(ErrorCode::kInvalidArgument,
                  spec.rig + ": cameras '" + rig[0].name + "' and '" + rig[1].name +
                      "' have the same centre: a stereo pair needs a baseline (spec/rig.md)");
  return cameras;
}

Result<std::optional<LoadedFrame>> FrameReader::next(const Cameras& cameras) {
  using Frame = std::optional<LoadedFrame>;
  if (total_ >= 0 && done_ >= total_) return Frame();
  const std::int64_t index = spec_.start + done_;
  Image left, right;
  std::int64_t ticks = 0, right_ticks = 0;
  STEREOCAST_ASSIGN_OR_RETURN(const bool more, left_->next(left, ticks));
  bool right_more = more;
  if (right_) {
    STEREOCAST_ASSIGN_OR_RETURN(right_more, right_->next(right, right_ticks));
  }
  if (more != right_more) {
    const PictureSource& ended = more ? *right_ : *left_;
    return Status(ErrorCode::kSizeMismatch,
                  "--left " + left_->name() + " and --right " + right_->name() +
                      " have different frame counts: " + ended.name() + " ends after frame " +
                      std::to_string(index - 1) + " (give --frames " + std::to_string(done_) +
                      " to take the common part)");
  }
  if (!more) {
    if (done_ == 0)
      return Status(ErrorCode::kUnsupportedFormat, left_->name() + ": no frame to encode");
    return Frame();
  }
  if (!spec_.frame_packed.empty()) {
    const Image packed = std::move(left);
    unpack(packed, spec_.packing, left, right);
  }
  if (!left_->video()) {
    if (!timestamp_ns_.empty()) {
      if (std::size_t(index) >= timestamp_ns_.size() || !timestamp_ns_[std::size_t(index)])
        return Status(ErrorCode::kParseError,
                      spec_.timestamps + ": no timestamp for frame " + std::to_string(index));
      ticks = ticks_of_ns(*timestamp_ns_[std::size_t(index)]);
    } else {
      ticks = std::llround(double(index) / spec_.fps * 90000);
    }
  }
  if (done_ > 0 && ticks <= last_timestamp_)
    return Status(ErrorCode::kUnsupportedFormat,
                  left_->name() + ": frame " + std::to_string(index) +
                      " is not presented after the one before (its time stamps do not increase)");
  last_timestamp_ = ticks;
  const std::int64_t number = left_->first_number() + index;
  const auto path_of = [&](const std::optional<FramePattern>& p) {
    return p ? p->path(number) : std::string();
  };
  LoadedFrame frame{ViewInput{cameras.left, std::move(left), {}}, std::nullopt, index, ticks};
  STEREOCAST_ASSIGN_OR_RETURN(frame.left.known_delta,
                              read_known(spec_, spec_.known_left, cameras.left.view,
                                         cameras.baseline, path_of(known_left_)));
  if (cameras.left_lens) {
    STEREOCAST_ASSIGN_OR_RETURN(frame.left, cameras.left_lens->apply(frame.left));
  }
  if (pair_) {
    frame.right = ViewInput{*cameras.right, std::move(right), {}};
    STEREOCAST_ASSIGN_OR_RETURN(frame.right->known_delta,
                                read_known(spec_, spec_.known_right, cameras.right->view,
                                           cameras.baseline, path_of(known_right_)));
    if (cameras.right_lens) {
      STEREOCAST_ASSIGN_OR_RETURN(frame.right, cameras.right_lens->apply(*frame.right));
    }
  }
  ++done_;
  return Frame(std::move(frame));
}

// True when `output` is an existing file that is also `input` (through any path or link).
namespace {

bool same_file(const std::string& output, const std::string& input) {
  std::error_code error;
  return !input.empty() && std::filesystem::exists(output, error) &&
         std::filesystem::equivalent(output, input, error);
}

}  // namespace

Status check_not_an_input(const std::string& output, const char* what,
                          const std::vector<std::string>& inputs) {
  if (output.empty() || output == "-") return Status::Ok();
  for (const std::string& input : inputs)
    if (same_file(output, input))
      return Status(ErrorCode::kInvalidArgument, std::string(what) + " " + output +
                                                     " is the input " + input +
                                                     ": it would be overwritten");
  return Status::Ok();
}

Status dump_deltas(const std::string& directory, const std::vector<ReferenceView>& views,
                   std::optional<std::int64_t> frame, const std::vector<std::string>& inputs) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error)
    return Status(ErrorCode::kIoError, "cannot create " + directory + ": " + error.message());
  for (const ReferenceView& view : views) {
    std::string name = view.name;
    if (frame) {
      char digits[32];
      std::snprintf(digits, sizeof digits, "_%06lld", static_cast<long long>(*frame));
      name += digits;
    }
    const std::string path = (std::filesystem::path(directory) / (name + ".exr")).string();
    STEREOCAST_RETURN_IF_ERROR(check_not_an_input(path, "--dump-delta", inputs));
    STEREOCAST_RETURN_IF_ERROR(write_delta(path, view.delta));
  }
  return Status::Ok();
}

void append_matches(std::string& csv, std::int64_t frame, const MatchReport& report) {
  char line[160];
  for (const SparseCorrespondence& c : report.inlier_pairs) {
    std::snprintf(line, sizeof line, "%lld,%.3f,%.3f,%.3f,%.3f\n", static_cast<long long>(frame),
                  double(c.x), double(c.y), double(c.other_x), double(c.other_y));
    csv += line;
  }
}

}  // namespace stereocast::enc_tool
