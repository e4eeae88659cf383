// The receiver as one entry point: stream bytes in, the views of cameras or the eyes of tracked
// viewers out. This is what stereocast-dec, stereocast-view and the examples use.
//
// A Decoder owns everything between the two: an incremental StreamReader (bytes may arrive in
// pieces, from a file, standard input or a caller's buffer; a unit is decoded as soon as its
// last byte is in, before the stream has ended), the current access unit's references with
// their exposure corrections, the placement of the scene in front of a display (chosen once,
// so the scene does not move between units), a pool of threads and their scratch. Damage in
// the stream costs only the damaged units: it is collected in take_errors() and decoding goes
// on (spec/bitstream.md §10). Rendering is deterministic: every view is one task with its own
// output, so the images are the same for any number of threads.
//
// Typical use:
//   Decoder decoder(options);
//   decoder.read_from(StreamFile::open(path).value());
//   while (decoder.next_unit().value())   // also reports errors: see below
//     decoder.render(cameras, images);
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "stereocast/bitstream.h"
#include "stereocast/composite.h"
#include "stereocast/display.h"
#include "stereocast/display_file.h"
#include "stereocast/stream_file.h"
#include "stereocast/unit_references.h"

namespace stereocast {

struct DecoderOptions {
  // >= 1; the calling thread counts as one. With two or more, the unit after the current one
  // is decoded on a thread of its own while the current one renders (what is handed out, and
  // when, is the same as with one).
  int threads = 1;
  // How each view is synthesised. Its `exposure` is set by the decoder from each unit.
  SynthesisOptions synthesis;
  // Return every reference to view 0's exposure (fit between the references) before warping,
  // and the output to the exposure interpolated at the desired view.
  bool compensate_exposure = true;
  ReadLimits limits;
  StartMode start = StartMode::kStreamStart;
  // Past the viewing zone a unit declares (spec/bitstream.md §8.1), ease the eyes back toward
  // it (viewing_zone.h) in render_eyes. Off, measurements see what the references give.
  bool zone_easing = false;
};

// One eye image pair of a tracked viewer.
struct StereoFrame {
  WarpedImage left, right;
};

class Decoder {
 public:
  explicit Decoder(DecoderOptions options = {});
  ~Decoder();
  Decoder(Decoder&&) noexcept;
  Decoder& operator=(Decoder&&) noexcept;

  // ---- Input: either a file the decoder reads as it needs units, or bytes pushed by the
  // caller (then next_unit() returns false while a unit is incomplete; close() ends input).
  void read_from(StreamFile file);
  void push(std::span<const std::uint8_t> bytes);
  void close();

  // Makes the next decodable unit current; false when there is none (the stream has ended,
  // or with pushed input, more bytes are needed: see done()). A unit that is damaged, or whose
  // planes do not fit its views, is skipped and reported in take_errors(). Fails only when the
  // file cannot be read (kIoError) or its first bytes are not a stream (kCorruptStream).
  Result<bool> next_unit();
  // The unit a head-track sample at `seconds` sees: advances while the unit after the current
  // one is not later than `seconds` (the first unit is taken for any time). False when no
  // unit could be decoded at all.
  Result<bool> advance_to(double seconds);
  // True once the input has ended and every unit has been handed out.
  bool done() const;
  // The damage met since the last call, in stream order, each with its §10 identifier.
  std::vector<StreamError> take_errors();

  // ---- The current unit (has_unit() must be true).
  bool has_unit() const;
  const UnitReferences& unit() const;
  std::uint64_t unit_position() const;  // 0-based among the units this decoder made current
  // Its time in seconds on the input's timeline: its timestamp in its stream's time base, and
  // for a later stream of the same input (streams one after another), shifted to follow the
  // previous stream's last unit (spec/track.md).
  double unit_seconds() const;

  // ---- Rendering from the current unit.
  // out[i] = the view of desired[i] (a camera in the scene frame); spans of one size.
  void render(std::span<const View> desired, std::span<WarpedImage> out);

  // The display the tracked viewers look at. Its placement, when the file gives one, wins;
  // else the stream's, else the default placement (default_placement: the middle of the unit's
  // reference centres at the nominal eye, scaled from view 0's δ), from the unit current when
  // first needed, and kept.
  void set_display(const DisplaySetup& setup);
  Result<Placement> placement();
  // Both eyes of each head pose (out[i] for poses[i]). A pose whose eye is on or behind the
  // screen gets its error in the returned list (ok for the others) and its frame is left as it
  // was. kInvalidArgument in every entry when there is no display or no unit.
  std::vector<Status> render_eyes(std::span<const Pose> poses, std::span<StereoFrame> out);

  int threads() const;

  // A decoder over a stream held in memory, its first unit current: the road from bytes an
  // encoder just wrote to their views (evaluations, demos, tests). Nothing may be damaged up to
  // that unit: kCorruptStream, naming the first damage, else when the stream has no unit.
  static Result<Decoder> of_whole_stream(std::span<const std::uint8_t> bytes,
                                         DecoderOptions options = {});

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace stereocast
