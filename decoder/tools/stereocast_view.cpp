// stereocast-view: an interactive receiver. A simulated head moves in front of the virtual
// screen (mouse, arrow keys; W/S toward and away), both eyes are synthesised live from the
// stream and shown as an anaglyph, side by side or top-bottom, with the frame time on screen.
//
// Keys: arrows move the head 1 cm, W/S toward/away 1 cm, L next layout, R reset, Q/Esc quit.
// A URL (udp://, rtp://, srt://) is watched live: joined wherever the programme is, the newest
// unit shown each frame with its latency from the sender, until the programme ends.
//
// Exit codes: 0 ok; 1 usage; 2 unreadable input (also no sender within --wait); 3 no window.
#include <SDL2/SDL.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "finite_option.h"
#include "live_receive.h"
#include "overlay_text.h"
#include "stereocast/decoder.h"
#include "stereocast/head_track.h"
#include "stereocast/process_memory.h"
#include "stereocast/stereo_layout.h"

#ifndef STEREOCAST_VERSION
#define STEREOCAST_VERSION "unknown"
#endif

namespace stereocast::view {
namespace {

struct Options : tools::InputOptions {
  std::string display, track, layout = "anaglyph";
  std::string zone_easing = "on";  // a viewer should not see past what the stream vouches for
  double fps = 30;
  long frames = 0;  // quit after this many frames (0: run until closed)
};

// The simulated head: an offset from the nominal eye in screen axes (right, up, toward).
struct HeadOffset {
  double right = 0, up = 0, toward = 0;
};

struct Viewer {
  DisplaySetup setup;
  Decoder decoder;
  std::optional<HeadTrack> track;
  StereoLayout layout = StereoLayout::kAnaglyph;
  HeadOffset head;
  StereoFrame frame;
  // Live input: read on a thread, and what the receiver has shown.
  std::unique_ptr<tools::LiveFeed> feed;
  std::unique_ptr<tools::LiveReport> report;
};

// Live rendering favours speed: the real-time configuration (splats, forward colours, the
// other references only filling; stereocast-dec defaults to facets with colours read back
// bicubically, for the best stills), both eyes at once on two threads.
DecoderOptions live_options(const Options& o) {
  DecoderOptions options;
  options.threads = 2;
  options.synthesis = real_time_synthesis();
  if (is_url(o.input)) options.start = StartMode::kMidStream;
  options.zone_easing = o.zone_easing == "on";
  return options;
}

// Live: hands what has arrived to the decoder and makes the newest complete unit current.
// False once the programme has ended and every unit is shown.
Result<bool> follow_live(Viewer& v) {
  const bool more = v.feed->pump(v.decoder);
  while (true) {
    STEREOCAST_ASSIGN_OR_RETURN(const bool next, v.decoder.next_unit());
    if (!next) break;
    v.report->shown(v.decoder);
  }
  for (const StreamError& e : v.decoder.take_errors())
    std::cerr << "stereocast-view: " << stream_error_name(e.id) << " at byte " << e.offset
              << " (skipped)\n";
  STEREOCAST_RETURN_IF_ERROR(v.feed->status());
  return more || !v.decoder.done();
}

Result<Viewer> load(const Options& o) {
  const bool url = is_url(o.input);
  STEREOCAST_ASSIGN_OR_RETURN(StreamFile file, tools::open_input(o, "stereocast-view"));
  STEREOCAST_ASSIGN_OR_RETURN(DisplaySetup setup,
                              o.display.empty()
                                  ? Result<DisplaySetup>(DisplaySetup{
                                        centred_display(0.531, 0.299, 960, 540, 0.6).value(), {}})
                                  : read_display_file(o.display));
  Viewer v{setup,        Decoder(live_options(o)),
           std::nullopt, *parse_stereo_layout(o.layout),
           {},           {},
           nullptr,      nullptr};
  Result<bool> first = false;
  if (url) {
    v.report = std::make_unique<tools::LiveReport>(o.input, file.transport());
    v.feed = std::make_unique<tools::LiveFeed>(std::move(file));
    // The window opens with the first picture: the next random-access unit.
    while (true) {
      STEREOCAST_ASSIGN_OR_RETURN(const bool going, follow_live(v));
      if (v.decoder.has_unit() || !going) break;
      SDL_Delay(5);
    }
    first = v.decoder.has_unit();
  } else {
    v.decoder.read_from(std::move(file));
    first = v.decoder.next_unit();
  }
  for (const StreamError& e : v.decoder.take_errors())
    std::cerr << "stereocast-view: " << o.input << ": " << stream_error_name(e.id) << " at byte "
              << e.offset << " (skipped)\n";
  if (!first.ok()) return first.status();
  if (!*first)
    return Status(ErrorCode::kCorruptStream, o.input + ": no access unit could be decoded");
  v.decoder.set_display(v.setup);
  STEREOCAST_RETURN_IF_ERROR(v.decoder.placement().status());
  if (!o.track.empty()) {
    TrackReadOptions t;
    t.trace_origin = v.setup.display.nominal_eye();
    t.frame_rate = o.fps;
    STEREOCAST_ASSIGN_OR_RETURN(v.track, read_head_track(o.track, t));
  }
  return v;
}

Pose head_pose(const Viewer& v, double seconds) {
  if (v.track) {  // replay, looping
    const std::vector<TrackSample>& s = v.track->samples;
    const double span = s.back().t - s.front().t;
    const double t = span > 0 ? s.front().t + std::fmod(seconds, span) : s.front().t;
    std::size_t i = 0;
    while (i + 1 < s.size() && s[i + 1].t <= t) ++i;
    return s[i].pose;
  }
  const Display& d = v.setup.display;
  Pose pose;
  pose.p = d.nominal_eye() + d.screen().right * v.head.right - d.screen().down * v.head.up +
           d.normal() * v.head.toward;
  return pose;
}

// Both eyes for the current head, composed in the current layout; "eye behind the screen"
// leaves the previous frame (and says so on screen).
Image render_frame(Viewer& v, double seconds, double last_ms, bool& eye_ok) {
  const Pose pose = head_pose(v, seconds);
  eye_ok = v.decoder.render_eyes({&pose, 1}, {&v.frame, 1}).front().ok();
  if (!eye_ok) return {};
  Image frame = v.layout == StereoLayout::kSeparate
                    ? v.frame.left.colour
                    : compose_stereo(v.frame.left.colour, v.frame.right.colour, v.layout);
  char text[96];
  if (v.report && v.report->last_latency_ms() >= 0)
    std::snprintf(text, sizeof text, "%.1f MS %s LATENCY %.0f MS", last_ms,
                  std::string(stereo_layout_name(v.layout)).c_str(), v.report->last_latency_ms());
  else
    std::snprintf(text, sizeof text, "%.1f MS %s", last_ms,
                  std::string(stereo_layout_name(v.layout)).c_str());
  draw_text(frame, 8, 8, text, 3);
  return frame;
}

void handle_key(Viewer& v, SDL_Keycode key, bool& quit) {
  constexpr double kStep = 0.01;
  switch (key) {
    case SDLK_LEFT:
      v.head.right -= kStep;
      break;
    case SDLK_RIGHT:
      v.head.right += kStep;
      break;
    case SDLK_UP:
      v.head.up += kStep;
      break;
    case SDLK_DOWN:
      v.head.up -= kStep;
      break;
    case SDLK_w:
      v.head.toward += kStep;
      break;
    case SDLK_s:
      v.head.toward -= kStep;
      break;
    case SDLK_r:
      v.head = {};
      break;
    case SDLK_l:
      v.layout = v.layout == StereoLayout::kAnaglyph     ? StereoLayout::kSideBySide
                 : v.layout == StereoLayout::kSideBySide ? StereoLayout::kTopBottom
                                                         : StereoLayout::kAnaglyph;
      break;
    case SDLK_q:
    case SDLK_ESCAPE:
      quit = true;
      break;
    default:
      break;
  }
}

// The head follows the mouse across the window: ±15 cm sideways, ±10 cm up and down.
void handle_mouse(Viewer& v, int x, int y, int width, int height) {
  v.head.right = (double(x) / width - 0.5) * 0.3;
  v.head.up = -(double(y) / height - 0.5) * 0.2;
}

int run(const Options& o) {
  Result<Viewer> loaded = load(o);
  if (!loaded.ok()) {
    std::cerr << "stereocast-view: " << loaded.status().to_string() << '\n';
    return 2;
  }
  Viewer& v = *loaded;
  if (SDL_Init(SDL_INIT_VIDEO) != 0) {
    std::cerr << "stereocast-view: cannot open a window: " << SDL_GetError() << '\n';
    return 3;
  }
  const int W = v.setup.display.screen().width_px, H = v.setup.display.screen().height_px;
  SDL_Window* window =
      SDL_CreateWindow("stereocast-view", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, W, H, 0);
  SDL_Renderer* renderer = window ? SDL_CreateRenderer(window, -1, 0) : nullptr;
  if (window && !renderer) renderer = SDL_CreateRenderer(window, -1, SDL_RENDERER_SOFTWARE);
  if (!renderer) {
    std::cerr << "stereocast-view: cannot open a window: " << SDL_GetError() << '\n';
    return 3;
  }
  SDL_Texture* texture = nullptr;
  int texture_w = 0, texture_h = 0;
  const auto start = std::chrono::steady_clock::now();
  double last_ms = 0;
  bool quit = false;
  for (long frame = 0; !quit && (o.frames == 0 || frame < o.frames); ++frame) {
    SDL_Event event;
    while (SDL_PollEvent(&event)) {
      if (event.type == SDL_QUIT) quit = true;
      if (event.type == SDL_KEYDOWN) handle_key(v, event.key.keysym.sym, quit);
      if (event.type == SDL_MOUSEMOTION && !v.track)
        handle_mouse(v, event.motion.x, event.motion.y, W, H);
    }
    if (v.feed) {
      const Result<bool> going = follow_live(v);
      if (!going.ok()) {
        std::cerr << "stereocast-view: " << going.status().to_string() << '\n';
        break;
      }
      if (!*going) break;  // the programme has ended
    }
    const auto t0 = std::chrono::steady_clock::now();
    bool eye_ok = true;
    const Image image =
        render_frame(v, std::chrono::duration<double>(t0 - start).count(), last_ms, eye_ok);
    last_ms = 1000 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!eye_ok) continue;  // an eye on or behind the screen: keep the last frame
    if (!texture || texture_w != image.width() || texture_h != image.height()) {
      if (texture) SDL_DestroyTexture(texture);
      texture = SDL_CreateTexture(renderer, SDL_PIXELFORMAT_RGB24, SDL_TEXTUREACCESS_STREAMING,
                                  image.width(), image.height());
      texture_w = image.width();
      texture_h = image.height();
    }
    SDL_UpdateTexture(texture, nullptr, image.data(), image.width() * 3);
    SDL_RenderClear(renderer);
    SDL_RenderCopy(renderer, texture, nullptr,
                   nullptr);  // side-by-side / top-bottom: scaled to fit
    SDL_RenderPresent(renderer);
  }
  if (texture) SDL_DestroyTexture(texture);
  SDL_DestroyRenderer(renderer);
  SDL_DestroyWindow(window);
  SDL_Quit();
  if (v.report) v.report->print_summary("stereocast-view");
  return 0;
}

}  // namespace
}  // namespace stereocast::view

int main(int argc, char** argv) {
  stereocast::keep_freed_memory();  // frame after frame: process_memory.h
  stereocast::view::Options o;
  CLI::App app{"stereocast-view: look at a stream with a simulated, or replayed, head"};
  app.set_version_flag("--version", std::string("stereocast-view ") + STEREOCAST_VERSION);
  stereocast::tools::add_input_options(app, o);
  app.add_option("--display", o.display,
                 "Display file (default: a 24\" monitor at 960x540, 0.6 m)");
  app.add_option("--layout", o.layout, "Start layout (L switches)")
      ->check(CLI::IsMember({"anaglyph", "side-by-side", "top-bottom"}))
      ->capture_default_str();
  app.add_option("--track", o.track, "Replay this head track (looping) instead of the mouse");
  app.add_option("--fps", o.fps, "Rows per second of an MPEG pose trace")
      ->check(stereocast::tools::finite_in(1e-3, 1e6))
      ->capture_default_str();
  app.add_option("--frames", o.frames, "Quit after this many frames (0: when closed)");
  app.add_option("--zone-easing", o.zone_easing,
                 "on: past the stream's declared viewing zone the eyes are eased back toward it")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app.footer(
      "Mouse: the head follows it across the window. Arrows: 1 cm steps; W/S: toward/away;\n"
      "L: next layout; R: reset; Q or Esc: quit.\n"
      "Examples: stereocast-view out/demo/boxes.scast --layout side-by-side\n"
      "          stereocast-view udp://127.0.0.1:5000     # a live programme");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 1, as documented.
    return app.exit(e) == 0 ? 0 : 1;
  }
  return stereocast::view::run(o);
}
