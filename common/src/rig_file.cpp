#include "stereocast/rig_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "stereocast/input_file.h"
#include "stereocast/json_error.h"
#include "stereocast/limits.h"

namespace stereocast {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;  // written files keep the schema's key order

ordered_json vec3_json(const Vec3& v) { return ordered_json::array({v.x, v.y, v.z}); }

ordered_json mat3_json(const Mat3& m) {
  return ordered_json::array({vec3_json(m.row(0)), vec3_json(m.row(1)), vec3_json(m.row(2))});
}

bool read_vec3(const json& value, Vec3& out) {
  if (!value.is_array() || value.size() != 3) return false;
  for (const json& e : value)
    if (!e.is_number()) return false;
  out = {value[0].get<double>(), value[1].get<double>(), value[2].get<double>()};
  return true;
}

bool read_mat3(const json& value, Mat3& out) {
  if (!value.is_array() || value.size() != 3) return false;
  Vec3 rows[3];
  for (int r = 0; r < 3; ++r)
    if (!read_vec3(value[r], rows[r])) return false;
  out = Mat3::from_rows(rows[0], rows[1], rows[2]);
  return true;
}

// The "distortion" entry, if any: absent, null and all zeros are no lens model (v1 files wrote
// zeros for a pinhole camera). Its validity against the camera is check_lens's business.
Result<std::optional<LensDistortion>> read_distortion(const json& cam) {
  if (!cam.contains("distortion") || cam["distortion"].is_null())
    return std::optional<LensDistortion>();
  const json& d = cam["distortion"];
  const Status bad(ErrorCode::kParseError,
                   "\"distortion\" must be [k1, k2, p1, p2] or [k1, k2, p1, p2, k3] (OpenCV's "
                   "radial-tangential model)");
  if (!d.is_array() || (d.size() != 4 && d.size() != 5)) return bad;
  double k[5] = {0, 0, 0, 0, 0};
  bool zero = true;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (!d[i].is_number()) return bad;
    k[i] = d[i].get<double>();
    zero = zero && k[i] == 0;
  }
  if (zero) return std::optional<LensDistortion>();
  return std::optional<LensDistortion>(LensDistortion{k[0], k[1], k[2], k[3], k[4], d.size() == 5});
}

std::string coefficients_text(const LensDistortion& lens) {
  char text[160];
  std::snprintf(text, sizeof text, "[%g, %g, %g, %g%s", lens.k1, lens.k2, lens.p1, lens.p2,
                lens.has_k3 ? "" : "]");
  std::string out = text;
  if (lens.has_k3) {
    std::snprintf(text, sizeof text, ", %g]", lens.k3);
    out += text;
  }
  return out;
}

// The view of one camera entry, from "K", "R", "C" or from "C", "U", "V", "O" (spec/rig.md).
Result<RigCamera> parse_view(const json& cam, const std::string& name, int width, int height) {
  const auto bad = [](const char* key, const char* what) {
    return Status(ErrorCode::kParseError, std::string("\"") + key + "\" must be " + what);
  };
  const bool krc = cam.contains("K") || cam.contains("R");
  const bool uvo = cam.contains("U") || cam.contains("V") || cam.contains("O");
  // Taking either form when both are given would silently drop a camera the file describes.
  if (krc && uvo)
    return Status(ErrorCode::kParseError,
                  R"(gives both "K", "R" and "U", "V", "O"; a camera is one form or the other)");
  if (!krc && !uvo)
    return Status(ErrorCode::kParseError,
                  R"(needs "C" and either "K", "R" (3x3, row-major) or "U", "V", "O")");
  Vec3 C;
  if (!cam.contains("C") || !read_vec3(cam["C"], C)) return bad("C", "[x, y, z]");
  if (krc) {
    Mat3 K, R;
    if (!cam.contains("K") || !read_mat3(cam["K"], K))
      return bad("K", "a 3x3 row-major matrix (with \"R\")");
    if (!cam.contains("R") || !read_mat3(cam["R"], R))
      return bad("R", "a 3x3 row-major matrix (with \"K\")");
    STEREOCAST_ASSIGN_OR_RETURN(const View view, View::from_krc(K, R, C, width, height));
    STEREOCAST_ASSIGN_OR_RETURN(const std::optional<LensDistortion> lens, read_distortion(cam));
    if (lens) STEREOCAST_RETURN_IF_ERROR(check_lens(*lens, K, width, height));
    return RigCamera{name, view, K, R, lens};
  }
  // The model acts on K⁻¹'s normalised coordinates, which P = [U | V | O] does not separate.
  STEREOCAST_ASSIGN_OR_RETURN(const std::optional<LensDistortion> lens, read_distortion(cam));
  if (lens)
    return Status(ErrorCode::kParseError,
                  R"("distortion" needs the "K", "R", "C" form (it acts on K⁻¹'s coordinates))");
  Vec3 U, V, O;
  for (auto [key, out] : {std::pair{"U", &U}, std::pair{"V", &V}, std::pair{"O", &O}})
    if (!cam.contains(key) || !read_vec3(cam[key], *out))
      return bad(key, "[x, y, z] (with the other two of \"U\", \"V\", \"O\")");
  STEREOCAST_ASSIGN_OR_RETURN(const View view, View::from_uvo(C, U, V, O, width, height));
  return RigCamera{name, view, std::nullopt, std::nullopt};
}

// One entry of "cameras"; `where` names it in messages, e.g. "cams.json: cameras[1]".
Result<RigCamera> parse_camera(const json& cam, const std::string& where) {
  const auto fail = [&](const std::string& what) {
    return Status(ErrorCode::kParseError, where + ": " + what);
  };
  if (!cam.is_object()) return fail("must be an object");
  if (!cam.contains("name") || !cam["name"].is_string() ||
      !is_valid_camera_name(cam["name"].get<std::string>()))
    return fail("\"name\" must be a non-empty string of letters, digits, '-' and '_'");
  const std::string name = cam["name"].get<std::string>();
  // The decoder's limit (limits.h, spec/bitstream.md §11): a rig the encoder accepts then
  // never gives a stream its own decoder refuses.
  for (const char* key : {"width", "height"}) {
    const std::string range =
        "\"" + std::string(key) + "\" must be an integer in 1.." + std::to_string(limits::kMaxSide);
    if (!cam.contains(key) || !cam[key].is_number_integer() || cam[key].get<long long>() <= 0)
      return fail(range);
    if (cam[key].get<long long>() > limits::kMaxSide)
      return Status(ErrorCode::kLimitExceeded,
                    where + ": " + range + ", got " + std::to_string(cam[key].get<long long>()));
  }
  Result<RigCamera> camera =
      parse_view(cam, name, cam["width"].get<int>(), cam["height"].get<int>());
  if (!camera.ok())
    return Status(camera.status().code(),
                  where + " (\"" + name + "\"): " + camera.status().message());
  return camera;
}

}  // namespace

Status check_lens(const LensDistortion& lens, const Mat3& K, int width, int height) {
  const std::string what = "\"distortion\" " + coefficients_text(lens);
  for (const double k : {lens.k1, lens.k2, lens.p1, lens.p2, lens.k3})
    if (!std::isfinite(k))
      return Status(ErrorCode::kInvalidArgument, what + ": coefficients must be finite");
  const std::optional<Mat3> K_inverse = inverse(K);
  if (!K_inverse) return Status(ErrorCode::kSingularCamera, "\"K\" is singular");
  // The imaged (distorted) radius of the farthest corner: the ideal points up to the radius
  // that images there are the ones the undistorted image can need.
  double corner = 0;
  for (const double x : {-0.5, width - 0.5})
    for (const double y : {-0.5, height - 0.5}) {
      const Vec3 n = *K_inverse * Vec3{x, y, 1};
      corner = std::max(corner, std::hypot(n.x / n.z, n.y / n.z));
    }
  const double f = 1 / norm(Vec3{(*K_inverse)(0, 0), (*K_inverse)(1, 0), 0});  // px per unit
  char text[256];
  // Radial map and its derivative; r up to 50 is 88.9° off axis, beyond any lens this
  // model describes.
  const double step = std::max(corner, 1e-3) / 4000;
  double reach = 0;
  for (double r = step; r <= 50; r += step) {
    const double r2 = r * r;
    const double imaged = r * (1 + r2 * (lens.k1 + r2 * (lens.k2 + r2 * lens.k3)));
    const double slope = 1 + r2 * (3 * lens.k1 + r2 * (5 * lens.k2 + r2 * 7 * lens.k3));
    if (!(slope > 0)) {
      std::snprintf(text, sizeof text,
                    ": the radial map stops increasing at radius %.4g (about %.0f px from the "
                    "principal point), inside the image (its farthest corner images at %.4g, "
                    "%.0f px): the lens model folds there and cannot be undone",
                    r, r * f, corner, corner * f);
      return Status(ErrorCode::kInvalidArgument, what + text);
    }
    if (imaged >= corner) {
      reach = r;
      break;
    }
  }
  if (reach == 0)
    return Status(ErrorCode::kInvalidArgument,
                  what +
                      ": the lens model images nothing at the image's corners within 88° "
                      "of the axis");
  // The whole map, tangential terms included, must keep its orientation over that disc.
  constexpr int kGrid = 64;
  const double h = 1e-6 * std::max(1.0, reach);
  for (int i = 0; i <= kGrid; ++i)
    for (int j = 0; j <= kGrid; ++j) {
      const double x = reach * (2.0 * i / kGrid - 1), y = reach * (2.0 * j / kGrid - 1);
      if (x * x + y * y > reach * reach) continue;
      double ax, ay, bx, by, cx, cy, dx, dy;
      lens.distort(x + h, y, ax, ay);
      lens.distort(x - h, y, bx, by);
      lens.distort(x, y + h, cx, cy);
      lens.distort(x, y - h, dx, dy);
      const double det = (ax - bx) * (cy - dy) - (ay - by) * (cx - dx);
      if (!(det > 0)) {
        double xd, yd;
        lens.distort(x, y, xd, yd);
        const Vec3 pixel = K * Vec3{xd, yd, 1};
        std::snprintf(text, sizeof text,
                      ": the lens model folds near pixel (%.0f, %.0f), inside the image, and "
                      "cannot be undone there",
                      pixel.x / pixel.z, pixel.y / pixel.z);
        return Status(ErrorCode::kInvalidArgument, what + text);
      }
    }
  return Status::Ok();
}

bool is_valid_camera_name(std::string_view name) {
  if (name.empty()) return false;
  for (char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') return false;
  return true;
}

Result<std::vector<RigCamera>> parse_rig(std::string_view json_text, const std::string& source) {
  json document;
  try {
    document = json::parse(json_text);
  } catch (const json::exception& e) {
    // e.what() says where: "[json.exception.parse_error.101] parse error at line 3, ...".
    return Status(ErrorCode::kParseError, source + ": " + detail::json_error_message(json_text, e));
  }
  if (!document.is_object() || !document.contains("cameras") || !document["cameras"].is_array() ||
      document["cameras"].empty())
    return Status(ErrorCode::kParseError,
                  source + ": expected {\"cameras\": [...]} with at least one camera");
  std::vector<RigCamera> cameras;
  for (std::size_t i = 0; i < document["cameras"].size(); ++i) {
    const std::string where = source + ": cameras[" + std::to_string(i) + "]";
    STEREOCAST_ASSIGN_OR_RETURN(RigCamera camera, parse_camera(document["cameras"][i], where));
    for (const RigCamera& earlier : cameras)
      if (earlier.name == camera.name)
        return Status(ErrorCode::kParseError, where + ": duplicate name \"" + earlier.name + "\"");
    cameras.push_back(std::move(camera));
  }
  return cameras;
}

Result<std::vector<RigCamera>> read_rig_file(const std::string& path) {
  STEREOCAST_ASSIGN_OR_RETURN(const std::string text,
                              read_text_file(path, "rig file", kMaxTextFileBytes));
  return parse_rig(text, path);
}

std::string rig_to_json(const std::vector<RigCamera>& cameras) {
  ordered_json list = ordered_json::array();
  for (const RigCamera& c : cameras) {
    ordered_json cam = {{"name", c.name}, {"width", c.view.width()}, {"height", c.view.height()}};
    if (c.K && c.R) {
      cam["K"] = mat3_json(*c.K);
      cam["R"] = mat3_json(*c.R);
      cam["C"] = vec3_json(c.view.C());
      if (c.distortion) {
        const LensDistortion& d = *c.distortion;
        cam["distortion"] = ordered_json::array({d.k1, d.k2, d.p1, d.p2});
        if (d.has_k3) cam["distortion"].push_back(d.k3);
      }
    } else {
      cam["C"] = vec3_json(c.view.C());
      cam["U"] = vec3_json(c.view.U());
      cam["V"] = vec3_json(c.view.V());
      cam["O"] = vec3_json(c.view.O());
    }
    list.push_back(cam);
  }
  return ordered_json{{"cameras", list}}.dump(2) + "\n";
}

Status write_rig_file(const std::string& path, const std::vector<RigCamera>& cameras) {
  std::ofstream out(path, std::ios::binary);
  out << rig_to_json(cameras);
  out.close();
  if (!out) return Status(ErrorCode::kIoError, path + ": cannot write");
  return Status::Ok();
}

}  // namespace stereocast
