#include "stereocast/display_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

#include "stereocast/input_file.h"
#include "stereocast/json_error.h"
#include "stereocast/limits.h"

namespace stereocast {
namespace {

using nlohmann::json;

// Field readers: each fails with a message naming the field ("screen.size_m").
class FieldReader {
 public:
  FieldReader(const json& object, std::string prefix, const std::string& source)
      : object_(object), prefix_(std::move(prefix)), source_(source) {}

  bool has(const char* key) const { return object_.contains(key); }
  Status vec(const char* key, int n, double* out) const {
    const json* v = find(key);
    if (!v || !v->is_array() || v->size() != std::size_t(n))
      return bad(key, std::to_string(n) + " numbers");
    for (int i = 0; i < n; ++i) {
      if (!(*v)[i].is_number()) return bad(key, std::to_string(n) + " numbers");
      out[i] = (*v)[i].get<double>();
    }
    return Status::Ok();
  }
  Status vec3(const char* key, Vec3& out) const {
    double v[3];
    STEREOCAST_RETURN_IF_ERROR(vec(key, 3, v));
    out = {v[0], v[1], v[2]};
    return Status::Ok();
  }
  Status number(const char* key, double& out) const {
    const json* v = find(key);
    if (!v || !v->is_number()) return bad(key, "a number");
    out = v->get<double>();
    return Status::Ok();
  }
  Status mat3(const char* key, Mat3& out) const {
    const json* v = find(key);
    if (!v || !v->is_array() || v->size() != 3) return bad(key, "a 3x3 row-major matrix");
    for (int r = 0; r < 3; ++r) {
      const json& row = (*v)[r];
      if (!row.is_array() || row.size() != 3) return bad(key, "a 3x3 row-major matrix");
      for (int c = 0; c < 3; ++c) {
        if (!row[c].is_number()) return bad(key, "a 3x3 row-major matrix");
        out(r, c) = row[c].get<double>();
      }
    }
    return Status::Ok();
  }

 private:
  const json* find(const char* key) const {
    return object_.contains(key) ? &object_[key] : nullptr;
  }
  Status bad(const char* key, const std::string& what) const {
    return Status(ErrorCode::kParseError, source_ + ": \"" + prefix_ + key + "\" must be " + what);
  }
  const json& object_;
  std::string prefix_;
  const std::string& source_;
};

Status read_screen(const json& j, const std::string& source, Screen& screen) {
  const FieldReader f(j, "screen.", source);
  double size[2], resolution[2];
  STEREOCAST_RETURN_IF_ERROR(f.vec3("origin", screen.origin));
  STEREOCAST_RETURN_IF_ERROR(f.vec3("right", screen.right));
  STEREOCAST_RETURN_IF_ERROR(f.vec3("down", screen.down));
  STEREOCAST_RETURN_IF_ERROR(f.vec("size_m", 2, size));
  STEREOCAST_RETURN_IF_ERROR(f.vec("resolution", 2, resolution));
  // Against the decoder's limit here, as numbers, before anything sized by them exists.
  const std::string range = source + ": \"screen.resolution\" must be two integers in 1.." +
                            std::to_string(limits::kMaxSide);
  for (double r : resolution) {
    if (!(r >= 1) || r != std::floor(r)) return Status(ErrorCode::kParseError, range);
    if (r > limits::kMaxSide) {
      char got[32];
      std::snprintf(got, sizeof got, "%.9g", r);
      return Status(ErrorCode::kLimitExceeded, range + " (the decoder's limit), got " + got);
    }
  }
  screen.width_m = size[0];
  screen.height_m = size[1];
  screen.width_px = int(resolution[0]);
  screen.height_px = int(resolution[1]);
  return Status::Ok();
}

Status read_viewer(const json& j, const std::string& source, Viewer& viewer) {
  const FieldReader f(j, "viewer.", source);
  if (f.has("ipd_m")) STEREOCAST_RETURN_IF_ERROR(f.number("ipd_m", viewer.ipd_m));
  if (f.has("receiver_to_eyes_m"))
    STEREOCAST_RETURN_IF_ERROR(f.vec3("receiver_to_eyes_m", viewer.receiver_to_eyes_m));
  if (f.has("eye_axis")) STEREOCAST_RETURN_IF_ERROR(f.vec3("eye_axis", viewer.eye_axis));
  if (f.has("nominal_distance_m"))
    STEREOCAST_RETURN_IF_ERROR(f.number("nominal_distance_m", viewer.nominal_distance_m));
  return Status::Ok();
}

Result<Placement> read_placement(const json& j, const std::string& source) {
  const FieldReader f(j, "placement.", source);
  double scale = 0;
  Mat3 R;
  Vec3 t;
  STEREOCAST_RETURN_IF_ERROR(f.number("scale", scale));
  STEREOCAST_RETURN_IF_ERROR(f.mat3("R", R));
  STEREOCAST_RETURN_IF_ERROR(f.vec3("t", t));
  Result<Placement> placement = Placement::create(scale, R, t);
  if (!placement.ok())
    return Status(placement.status().code(), source + ": " + placement.status().message());
  return placement;
}

}  // namespace

Result<DisplaySetup> parse_display(std::string_view json_text, const std::string& source) {
  json document;
  try {
    document = json::parse(json_text);
  } catch (const json::exception& e) {
    return Status(ErrorCode::kParseError, source + ": " + detail::json_error_message(json_text, e));
  }
  if (!document.is_object() || !document.contains("screen") || !document["screen"].is_object())
    return Status(ErrorCode::kParseError, source + ": expected an object with a \"screen\" object");
  Screen screen;
  Viewer viewer;
  STEREOCAST_RETURN_IF_ERROR(read_screen(document["screen"], source, screen));
  if (document.contains("viewer")) {
    if (!document["viewer"].is_object())
      return Status(ErrorCode::kParseError, source + ": \"viewer\" must be an object");
    STEREOCAST_RETURN_IF_ERROR(read_viewer(document["viewer"], source, viewer));
  }
  Result<Display> display = Display::create(screen, viewer);
  if (!display.ok())
    return Status(display.status().code(), source + ": " + display.status().message());
  DisplaySetup setup{*display, std::nullopt};
  if (document.contains("placement") && !document["placement"].is_null()) {
    if (!document["placement"].is_object())
      return Status(ErrorCode::kParseError, source + ": \"placement\" must be an object");
    STEREOCAST_ASSIGN_OR_RETURN(Placement placement, read_placement(document["placement"], source));
    setup.placement = placement;
  }
  return setup;
}

Result<DisplaySetup> read_display_file(const std::string& path) {
  STEREOCAST_ASSIGN_OR_RETURN(const std::string text,
                              read_text_file(path, "display file", kMaxTextFileBytes));
  return parse_display(text, path);
}

}  // namespace stereocast
