// The committed conformance suite (tests/conformance, spec/conformance.md): every valid
// stream decodes to the planes whose MD5s the manifest lists and prints the expected --log;
// every invalid stream fails with the listed error id at the listed offset. Fuzz crash
// reproducers (tests/fuzz/regressions) read without crashing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "stereocast/bitstream.h"
#include "stereocast/plane_digest.h"

namespace stereocast {
namespace {

const std::string kSuite = STEREOCAST_CONFORMANCE_DIR;

std::vector<std::uint8_t> load(const std::string& name) {
  Result<std::vector<std::uint8_t>> b = read_file_bytes(kSuite + "/" + name);
  EXPECT_TRUE(b.ok()) << name;
  return b.ok() ? *b : std::vector<std::uint8_t>{};
}

nlohmann::json manifest() {
  std::ifstream f(kSuite + "/manifest.json");
  return nlohmann::json::parse(f);
}

// The lossy conformance bound of spec §9.3 against the reference decode.
void expect_within_jpeg_bound(const Image& got, const std::vector<std::uint8_t>& ref) {
  ASSERT_EQ(got.size(), ref.size());
  double sq = 0;
  int worst = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const int d = std::abs(int(got.data()[i]) - int(ref[i]));
    worst = std::max(worst, d);
    sq += double(d) * d;
  }
  EXPECT_LE(worst, 8);
  EXPECT_LE(std::sqrt(sq / double(ref.size())), 1.0);
}

// A JPEG line's texture CRC is informative (spec §9.2): compared with it masked.
std::string mask_jpeg_crcs(std::string log) {
  for (std::size_t at = log.find("texture jpeg "); at != std::string::npos;
       at = log.find("texture jpeg ", at + 1))
    log.replace(at + 13, 8, "--------");
  return log;
}

TEST(BitstreamConformance, ManifestCoversTheSuite) {
  const auto m = manifest();
  int valid = 0, invalid = 0;
  for (const auto& e : m) (e["valid"].get<bool>() ? valid : invalid)++;
  EXPECT_GE(valid, 15);
  EXPECT_GE(invalid, 26);
}

// spec/conformance.md: the first error of some invalid stream is each identifier of §10.
TEST(BitstreamConformance, EveryErrorIdentifierHasAStream) {
  std::set<std::string> first_errors;
  for (const auto& e : manifest())
    if (!e["valid"].get<bool>()) first_errors.insert(e["error"].get<std::string>());
  for (int id = 0; id <= static_cast<int>(StreamErrorId::kInvalidDeltaMapping); ++id) {
    const std::string name(stream_error_name(static_cast<StreamErrorId>(id)));
    EXPECT_TRUE(first_errors.count(name)) << name;
  }
}

TEST(BitstreamConformance, ValidStreamsDecodeToTheListedPlanes) {
  for (const auto& e : manifest()) {
    if (!e["valid"].get<bool>()) continue;
    const std::string file = e["file"];
    Result<DecodedStream> s = read_stream(load(file), {}, true);
    ASSERT_TRUE(s.ok()) << file << ": " << s.status().to_string();
    EXPECT_TRUE(s->errors.empty()) << file;
    ASSERT_EQ(s->units.size(), e["units"].get<std::size_t>()) << file;
    std::string log;
    for (std::size_t u = 0; u < s->units.size(); ++u)
      log += unit_log_lines(s->units[u], s->unit_info[u]);
    const auto expected_log = load(e["log"]);
    EXPECT_EQ(mask_jpeg_crcs(log), mask_jpeg_crcs({expected_log.begin(), expected_log.end()}))
        << file;
    for (const auto& p : e["planes"]) {
      const ReferenceView& rv = s->units.at(p["unit"]).views.at(p["view"]);
      const ViewCodingInfo& info = s->unit_info.at(p["unit"]).views.at(p["view"]);
      EXPECT_EQ(md5_hex(delta_plane_bytes(rv.delta)), p["delta_md5"]) << file;
      if (p.contains("delta_picture_md5")) {
        EXPECT_EQ(md5_hex(info.delta_picture), p["delta_picture_md5"]) << file;
      }
      // A layer exactly where the manifest lists one (spec §8.2: an ignored one gives none).
      EXPECT_EQ(rv.occlusion.has_value(), p.contains("occlusion_md5")) << file;
      if (rv.occlusion && p.contains("occlusion_md5")) {
        EXPECT_EQ(md5_hex(occlusion_layer_bytes(*rv.occlusion)), p["occlusion_md5"]) << file;
        EXPECT_EQ(info.occlusion_samples, p["occlusion_samples"].get<std::uint64_t>()) << file;
      }
      if (p["texture_exact"].get<bool>())
        EXPECT_EQ(md5_hex(texture_conformance_bytes(rv, info)), p["texture_md5"]) << file;
      else
        expect_within_jpeg_bound(rv.texture, load(p["texture_reference"]));
    }
  }
}

TEST(BitstreamConformance, InvalidStreamsFailWithTheListedError) {
  for (const auto& e : manifest()) {
    if (e["valid"].get<bool>()) continue;
    const std::string file = e["file"];
    StreamReader reader;
    reader.keep_pictures(true);
    reader.push(load(file));
    reader.close();
    std::vector<DecodedUnit> units;
    while (auto u = reader.next()) units.push_back(std::move(*u));
    ASSERT_FALSE(reader.errors().empty()) << file;
    // The --log (spec §9.2): unit lines after the errors of the damage before them.
    const std::vector<StreamError>& errors = reader.errors();
    std::string log;
    std::size_t k = 0;
    for (const DecodedUnit& u : units) {
      while (k < errors.size() && errors[k].offset < u.info.offset)
        log += error_log_line(errors[k++]);
      log += unit_log_lines(u.unit, u.info);
    }
    while (k < errors.size()) log += error_log_line(errors[k++]);
    const auto expected_log = load(e["log"]);
    EXPECT_EQ(mask_jpeg_crcs(log), mask_jpeg_crcs({expected_log.begin(), expected_log.end()}))
        << file;
    EXPECT_EQ(stream_error_name(reader.errors().front().id), e["error"].get<std::string>()) << file;
    EXPECT_EQ(reader.errors().front().offset, e["offset"].get<std::uint64_t>()) << file;
    EXPECT_EQ(units.size(), e["intact_units"].get<std::size_t>()) << file;
  }
}

TEST(BitstreamConformance, FuzzRegressionsReadWithoutCrashing) {
  const std::filesystem::path dir = STEREOCAST_FUZZ_REGRESSIONS_DIR;
  ReadLimits limits;
  limits.max_width = limits.max_height = 4096;
  int files = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    if (f.path().filename() == "README.md") continue;
    Result<std::vector<std::uint8_t>> b = read_file_bytes(f.path().string());
    ASSERT_TRUE(b.ok());
    Result<DecodedStream> s = read_stream(*b, limits);
    if (s.ok()) {
      EXPECT_FALSE(s->units.empty());
    }
    ++files;
  }
  EXPECT_GE(files, 1);
}

}  // namespace
}  // namespace stereocast
