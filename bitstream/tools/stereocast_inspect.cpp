// stereocast-inspect FILE: the structure of a .scast stream (spec/inspect.md).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "help_or_version.h"
#include "stereocast/base_view.h"
#include "stereocast/bitstream.h"
#include "stereocast/container.h"
#include "stereocast/plane_digest.h"

#ifndef STEREOCAST_VERSION
#define STEREOCAST_VERSION "0"
#endif

namespace {

using namespace stereocast;
using nlohmann::json;

constexpr const char* kUsage =
    "usage: stereocast-inspect [--json | --check | --log | --extract-base-view OUT] FILE\n"
    "Prints the structure of a stereocast stream (FILE '-' reads standard input; a .ts,\n"
    ".mkv or .mp4 that carries one gives its stream, offsets counted in it).\n"
    "  (default)  chunks, units, views, cameras, plane sizes, timestamps, errors\n"
    "  --json     the same as JSON (schema: spec/inspect.schema.json)\n"
    "  --check    validates everything; exits 1 with the first violation\n"
    "  --log      one line per access unit and view with the CRC-32 of each decoded\n"
    "             plane (format: spec/bitstream.md section 9.2)\n"
    "  --extract-base-view OUT\n"
    "             video profile: view 0's texture as an ordinary HEVC video, OUT's\n"
    "             extension choosing the form: .hevc (raw), .mkv, .mp4 or .ts\n"
    "  --help, --version\n"
    "Exit status: 0 valid, 1 invalid stream, 2 usage or I/O error.\n";

struct Inspection {
  std::optional<StreamHeader> header;
  std::vector<DecodedUnit> units;
  std::vector<StreamError> errors;
};

Inspection inspect(const std::vector<std::uint8_t>& bytes) {
  StreamReader reader;
  reader.keep_pictures(true);  // video profile: --log hashes the HEVC pictures (spec §9.1)
  reader.push(bytes);
  reader.close();
  Inspection out;
  while (auto u = reader.next()) out.units.push_back(std::move(*u));
  out.header = reader.header();
  out.errors = reader.errors();
  return out;
}

json vec(const Vec3& v) { return json::array({v.x, v.y, v.z}); }

json to_json(const std::string& file, const Inspection& in) {
  json j;
  j["file"] = file;
  if (in.header) {
    const StreamHeader& h = *in.header;
    j["header"] = {
        {"version", std::to_string(h.version_major) + "." + std::to_string(h.version_minor)},
        {"profile", h.profile},
        {"time_base", {h.time_base.numerator, h.time_base.denominator}},
        {"max_width", h.max_width},
        {"max_height", h.max_height},
        {"max_views", h.max_views}};
  }
  j["units"] = json::array();
  for (const DecodedUnit& u : in.units) {
    json ju = {{"offset", u.info.offset},
               {"size", u.info.size},
               {"index", u.unit.index},
               {"timestamp", u.unit.timestamp},
               {"has_stream_header", u.info.has_stream_header},
               {"random_access", u.info.random_access},
               {"chunks", json::array()},
               {"views", json::array()}};
    if (in.header) ju["seconds"] = in.header->time_base.seconds(u.unit.timestamp);
    for (const ChunkInfo& c : u.info.chunks)
      ju["chunks"].push_back({{"offset", c.offset}, {"type", c.type}, {"length", c.length}});
    if (u.unit.placement) {
      const Placement& p = *u.unit.placement;
      json R = json::array();
      for (int r = 0; r < 3; ++r) R.push_back(vec(p.R.row(r)));
      ju["placement"] = {{"scale", p.scale}, {"R", R}, {"t", vec(p.t)}};
    }
    for (std::size_t v = 0; v < u.unit.views.size(); ++v) {
      const ReferenceView& rv = u.unit.views[v];
      const ViewCodingInfo& ci = u.info.views[v];
      ju["views"].push_back({{"name", rv.name},
                             {"width", rv.view.width()},
                             {"height", rv.view.height()},
                             {"C", vec(rv.view.C())},
                             {"U", vec(rv.view.U())},
                             {"V", vec(rv.view.V())},
                             {"O", vec(rv.view.O())},
                             {"texture",
                              {{"coding", texture_coding_name(ci.texture_coding)},
                               {"predictor", predictor_name(ci.texture_predictor)},
                               {"subtract_green", ci.texture_subtract_green},
                               {"bytes", ci.texture_bytes}}},
                             {"delta",
                              {{"predictor", predictor_name(ci.delta_predictor)},
                               {"bytes", ci.delta_bytes},
                               {"offset", ci.delta_offset},
                               {"step", ci.delta_step},
                               {"unknown_samples", ci.unknown_samples}}},
                             {"correspondences", rv.correspondences.size()}});
      if (rv.occlusion)
        ju["views"].back()["occlusion"] = {{"bytes", ci.occlusion_bytes},
                                           {"samples", ci.occlusion_samples}};
    }
    j["units"].push_back(ju);
  }
  j["errors"] = json::array();
  for (const StreamError& e : in.errors)
    j["errors"].push_back(
        {{"id", stream_error_name(e.id)}, {"offset", e.offset}, {"message", e.message}});
  j["valid"] = in.errors.empty() && !in.units.empty();
  return j;
}

void print_text(const std::string& file, const Inspection& in) {
  std::cout << file << "\n";
  if (in.header)
    std::cout << "  stream header: version " << in.header->version_major << "."
              << in.header->version_minor << ", profile " << in.header->profile << ", time base "
              << in.header->time_base.numerator << "/" << in.header->time_base.denominator
              << " s, limits " << in.header->max_width << "x" << in.header->max_height << ", "
              << in.header->max_views << " views\n";
  for (const DecodedUnit& u : in.units) {
    std::cout << "  unit " << u.unit.index << " at byte " << u.info.offset << " (" << u.info.size
              << " bytes), timestamp " << u.unit.timestamp
              << (u.info.has_stream_header ? ", with stream header" : "")
              << (u.unit.placement ? ", placement" : "") << "\n    chunks:";
    for (const ChunkInfo& c : u.info.chunks) std::cout << " " << c.type << "(" << c.length << ")";
    std::cout << "\n";
    for (const std::string& note : u.info.notes) std::cout << "    note: " << note << "\n";
    for (std::size_t v = 0; v < u.unit.views.size(); ++v) {
      const ReferenceView& rv = u.unit.views[v];
      const ViewCodingInfo& ci = u.info.views[v];
      const Vec3 C = rv.view.C(), O = rv.view.O(), U = rv.view.U(), V = rv.view.V();
      std::printf(
          "    view %zu %s %dx%d C=(%g, %g, %g) U=(%g, %g, %g) V=(%g, %g, %g) O=(%g, %g, %g)\n", v,
          rv.name.c_str(), rv.view.width(), rv.view.height(), C.x, C.y, C.z, U.x, U.y, U.z, V.x,
          V.y, V.z, O.x, O.y, O.z);
      std::printf(
          "      texture %s (%s%s) %llu bytes; delta %llu bytes, step %.6g, offset %.6g, "
          "%llu unknown; %zu correspondences\n",
          texture_coding_name(ci.texture_coding).c_str(),
          predictor_name(ci.texture_predictor).c_str(),
          ci.texture_subtract_green ? ", G R-G B-G" : "",
          static_cast<unsigned long long>(ci.texture_bytes),
          static_cast<unsigned long long>(ci.delta_bytes), ci.delta_step, ci.delta_offset,
          static_cast<unsigned long long>(ci.unknown_samples), rv.correspondences.size());
      if (rv.occlusion)
        std::printf("      occlusion layer %llu samples, %llu bytes\n",
                    static_cast<unsigned long long>(ci.occlusion_samples),
                    static_cast<unsigned long long>(ci.occlusion_bytes));
      std::fflush(stdout);
    }
  }
  for (const StreamError& e : in.errors)
    std::cout << "  error " << stream_error_name(e.id) << " at byte " << e.offset << ": "
              << e.message << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string mode, file, base_view_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (const std::optional<int> answered = stereocast::tools::help_or_version(
            a, kUsage,
            std::string("stereocast-inspect ") + STEREOCAST_VERSION + " (bitstream " +
                std::to_string(kBitstreamVersionMajor) + "." +
                std::to_string(kBitstreamVersionMinor) + ")"))
      return *answered;
    if ((a == "--json" || a == "--check" || a == "--log") && mode.empty()) {
      mode = a;
    } else if (a == "--extract-base-view" && mode.empty() && i + 1 < argc) {
      mode = a;
      base_view_path = argv[++i];
    } else if (file.empty() && (a == "-" || a.rfind("--", 0) != 0)) {
      file = a;
    } else {
      std::cerr << "stereocast-inspect: unexpected argument '" << a << "'\n" << kUsage;
      return 2;
    }
  }
  if (file.empty()) {
    std::cerr << "stereocast-inspect: no FILE given\n" << kUsage;
    return 2;
  }
  // A container (MPEG-TS, Matroska, MP4) gives its elementary stream; offsets are in it.
  Result<std::vector<std::uint8_t>> bytes = read_programme_bytes(file);
  if (!bytes.ok()) {
    std::cerr << "stereocast-inspect: " << bytes.status().message() << "\n";
    return 2;
  }
  if (mode == "--extract-base-view") {
    if (base_view_path == file) {
      std::cerr << "stereocast-inspect: --extract-base-view would overwrite its input\n";
      return 2;
    }
    Result<BaseView> base = base_view_of(*bytes);
    Status written = base.ok() ? write_base_view(*base, base_view_path) : base.status();
    if (!written.ok()) {
      std::cerr << "stereocast-inspect: " << written.message() << "\n";
      return written.code() == ErrorCode::kCorruptStream ? 1 : 2;
    }
    std::cout << base_view_path << ": " << base->pictures.size() << " pictures, " << base->width
              << "x" << base->height << "\n";
    return 0;
  }
  const Inspection in = inspect(*bytes);
  const bool valid = in.errors.empty() && !in.units.empty();
  if (mode == "--check") {
    if (valid) {
      std::cout << file << ": valid, " << in.units.size() << " access units\n";
      return 0;
    }
    if (in.errors.empty()) {
      std::cerr << file << ": invalid: no access unit\n";
    } else {
      const StreamError& e = in.errors.front();
      std::cerr << file << ": invalid: " << stream_error_name(e.id) << " at byte " << e.offset
                << ": " << e.message << "\n";
    }
    return 1;
  }
  if (mode == "--log") {
    // Units and errors in stream order (spec §9.2).
    std::size_t e = 0;
    for (const DecodedUnit& u : in.units) {
      while (e < in.errors.size() && in.errors[e].offset < u.info.offset)
        std::cout << error_log_line(in.errors[e++]);
      std::cout << unit_log_lines(u.unit, u.info);
    }
    while (e < in.errors.size()) std::cout << error_log_line(in.errors[e++]);
  } else if (mode == "--json") {
    std::cout << to_json(file, in).dump(2) << "\n";
  } else {
    print_text(file, in);
  }
  return valid ? 0 : 1;
}
