// Round trips, limits and error reporting of the v1 bitstream.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "../support/stream_units.h"
#include "conformance_scene.h"
#include "stereocast/bitstream.h"
#include "stream_surgery.h"

namespace stereocast {
namespace {

using conformance::EditableStream;
using conformance::make_unit;

using ::stereocast::testing::write_units;

void expect_same_camera(const View& a, const View& b) {
  EXPECT_EQ(a.C(), b.C());
  EXPECT_EQ(a.P(), b.P());
  EXPECT_EQ(a.width(), b.width());
  EXPECT_EQ(a.height(), b.height());
}

// δ within step/2 (plus float rounding) of the input; unknown exactly where it was unknown.
void expect_delta_close(const DeltaMap& in, const DeltaMap& out, double step) {
  ASSERT_TRUE(in.same_size(out));
  for (std::size_t i = 0; i < in.size(); ++i) {
    const float a = in.data()[i], b = out.data()[i];
    ASSERT_EQ(std::isnan(a), std::isnan(b)) << i;
    if (!std::isnan(a)) {
      ASSERT_LE(std::abs(double(a) - double(b)), step / 2 + 1e-6 * a) << i;
    }
  }
}

TEST(Bitstream, LosslessRoundTripIsExactForTexturesAndCameras) {
  AccessUnit unit = make_unit(64, 48, 2, 7, 3003);
  unit.placement = *Placement::create(2.0, Mat3::identity(), Vec3{0, 0, 1});
  const auto bytes = write_units({unit});
  Result<DecodedStream> s = read_stream(bytes);
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  EXPECT_TRUE(s->errors.empty());
  ASSERT_EQ(s->units.size(), 1u);
  const AccessUnit& got = s->units[0];
  EXPECT_EQ(got.index, 7u);
  EXPECT_EQ(got.timestamp, 3003);
  ASSERT_TRUE(got.placement);
  EXPECT_EQ(got.placement->scale, 2.0);
  ASSERT_EQ(got.views.size(), 2u);
  for (std::size_t v = 0; v < 2; ++v) {
    EXPECT_EQ(got.views[v].name, unit.views[v].name);
    expect_same_camera(got.views[v].view, unit.views[v].view);
    EXPECT_EQ(got.views[v].texture, unit.views[v].texture);
    expect_delta_close(unit.views[v].delta, got.views[v].delta,
                       s->unit_info[0].views[v].delta_step);
    ASSERT_EQ(got.views[v].correspondences.size(), unit.views[v].correspondences.size());
  }
  EXPECT_EQ(got.views[1].correspondences[2].other_x, unit.views[1].correspondences[2].other_x);
}

TEST(Bitstream, EveryPredictorAndColourTransformIsLossless) {
  const AccessUnit unit = make_unit(37, 23, 1, 0, 0);  // odd sizes: mask padding, edges
  for (Predictor p : {Predictor::kNone, Predictor::kLeft, Predictor::kMed})
    for (bool green : {false, true}) {
      StreamOptions o;
      o.texture_predictor = p;
      o.delta_predictor = p;
      o.texture_subtract_green = green;
      Result<DecodedStream> s = read_stream(write_units({unit}, o));
      ASSERT_TRUE(s.ok());
      EXPECT_EQ(s->units[0].views[0].texture, unit.views[0].texture);
      expect_delta_close(unit.views[0].delta, s->units[0].views[0].delta,
                         s->unit_info[0].views[0].delta_step);
    }
}

TEST(Bitstream, DeltaStepForDisparityMeetsItsBound) {
  AccessUnit unit = make_unit(64, 48, 1, 0, 0);
  const View& view = unit.views[0].view;
  StreamOptions o;
  o.delta_step = delta_step_for_disparity(view, 1.0, 1.0 / 20);
  Result<DecodedStream> s = read_stream(write_units({unit}, o));
  ASSERT_TRUE(s.ok());
  // Disparity at baseline 1: D = δ·b/|U|; its error at most 1/20 px.
  const double u = norm(view.U());
  double worst = 0;
  for (std::size_t i = 0; i < unit.views[0].delta.size(); ++i) {
    const float a = unit.views[0].delta.data()[i], b = s->units[0].views[0].delta.data()[i];
    if (!std::isnan(a)) worst = std::max(worst, std::abs(double(a) - double(b)) / u);
  }
  EXPECT_LE(worst, 1.0 / 20 + 1e-4);
  EXPECT_GT(worst, 1.0 / 80);  // the step is as coarse as allowed, not needlessly fine
}

TEST(Bitstream, DeltaStepForPlaneTellsWhenOneSampleCoarsensThePlane) {
  AccessUnit unit = make_unit(64, 48, 1, 0, 0);
  DeltaMap& delta = unit.views[0].delta;
  const double requested = 1e-5;  // the scene's δ spans 0.125 .. 0.67: range / 65535 < 1e-5
  EXPECT_EQ(delta_step_for_plane(delta, requested), requested);
  delta.at(5, 5) = 1000.0f;  // one stray sample
  const double step = delta_step_for_plane(delta, requested);
  EXPECT_GT(step, 1000.0 / 65535 * 0.999);
  StreamOptions o;
  o.delta_step = requested;
  Result<DecodedStream> s = read_stream(write_units({unit}, o));
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->unit_info[0].views[0].delta_step, step);  // what the writer used
  DeltaMap unknown(4, 4);
  unknown.fill(kUnknownDelta);
  EXPECT_EQ(delta_step_for_plane(unknown, requested), 1.0);  // every sample unknown
}

TEST(Bitstream, JpegTextureIsWithinTheStatedBound) {
  const AccessUnit unit = make_unit(64, 48, 1, 0, 0);
  StreamOptions o;
  o.texture = TextureCoding::kJpeg;
  o.jpeg_quality = 95;
  Result<DecodedStream> s = read_stream(write_units({unit}, o));
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->unit_info[0].views[0].texture_coding, TextureCoding::kJpeg);
  const Image& a = unit.views[0].texture;
  const Image& b = s->units[0].views[0].texture;
  double sq = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sq += std::pow(double(a.data()[i]) - b.data()[i], 2);
  EXPECT_LT(std::sqrt(sq / double(a.size())), 16.0);  // noisy, saturated synthetic texture, 4:2:0
  EXPECT_GT(std::sqrt(sq / double(a.size())), 0.0);   // really lossy
}

TEST(Bitstream, WriterRejectsMismatchedPlanes) {
  AccessUnit unit = make_unit(16, 8, 1, 0, 0);
  unit.views[0].delta = DeltaMap(8, 8);
  StreamWriter w({});
  EXPECT_EQ(w.add(unit).code(), ErrorCode::kSizeMismatch);
  unit = make_unit(16, 8, 1, 0, 0);
  unit.views[0].delta.at(0, 0) = -1.0f;
  EXPECT_EQ(w.add(unit).code(), ErrorCode::kInvalidArgument);
  unit = make_unit(16, 8, 1, 0, 0);
  unit.views[0].name = "bad name";
  EXPECT_EQ(w.add(unit).code(), ErrorCode::kInvalidArgument);
}

TEST(Bitstream, WriterRefusesUnitsBeyondTheDecodedSizeBudget) {
  // Judged from the views' sizes before their planes are looked at (these have none).
  AccessUnit unit;
  for (int v = 0; v < 2; ++v)
    unit.views.push_back(
        {"cam" + std::to_string(v), *View::pinhole(8192, 8193, 8192, {}), {}, {}, {}});
  StreamWriter w({});
  EXPECT_EQ(w.add(unit).code(), ErrorCode::kLimitExceeded);
}

TEST(Bitstream, StreamHeaderIsRepeatedAtTheInterval) {
  std::vector<AccessUnit> units;
  for (int i = 0; i < 5; ++i) units.push_back(make_unit(16, 12, 1, i, 3000 * i));
  StreamOptions o;
  o.header_interval = 2;
  Result<DecodedStream> s = read_stream(write_units(units, o));
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s->units.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(s->unit_info[i].has_stream_header, i % 2 == 0) << i;
}

TEST(Bitstream, EveryTruncatedPrefixFailsCleanly) {
  const auto bytes = write_units({make_unit(16, 12, 2, 0, 0)});
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    Result<DecodedStream> s = read_stream(std::span(bytes.data(), n));
    ASSERT_FALSE(s.ok()) << n;
    EXPECT_EQ(s.status().code(), ErrorCode::kCorruptStream) << n;
  }
  EXPECT_TRUE(read_stream(bytes).ok());
}

TEST(Bitstream, TrailingBytesAreReported) {
  auto bytes = write_units({make_unit(16, 12, 1, 0, 0)});
  bytes.push_back(0xEE);
  Result<DecodedStream> s = read_stream(bytes);
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s->errors.size(), 1u);
  EXPECT_EQ(s->errors[0].id, StreamErrorId::kMissingSync);
  EXPECT_EQ(s->errors[0].offset, bytes.size() - 1);
}

TEST(Bitstream, HugeDimensionsAreRefusedBeforeAllocating) {
  // A header and a view claiming 100000x100000 (30 GB of texture) with tiny planes: the
  // reader must refuse them from the sizes alone.
  EditableStream s = EditableStream::split(write_units({make_unit(16, 12, 1, 0, 0)}));
  auto& shdr = s.chunks[s.find("SHDR")].payload;
  conformance::put_u32(shdr, 12, 100000);
  conformance::put_u32(shdr, 16, 100000);
  Result<DecodedStream> r = read_stream(s.join());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kLimitExceeded);

  // Raise the decoder's limits above the header's: the VIEW's own size is then the check,
  // first against the decoded-size budget (10^10 samples) ...
  auto& view = s.chunks[s.find("VIEW")].payload;
  conformance::put_u32(view, 2, 100000);
  conformance::put_u32(view, 6, 100000);
  ReadLimits limits;
  limits.max_width = limits.max_height = 200000;
  Result<DecodedStream> big = read_stream(s.join(), limits);
  ASSERT_FALSE(big.ok());
  EXPECT_NE(big.status().message().find("decoded_size_exceeded"), std::string::npos)
      << big.status().message();
  // ... and within a budget raised too, against the zstd frame, which declares the true size.
  limits.max_unit_samples = std::uint64_t{1} << 40;
  big = read_stream(s.join(), limits);
  ASSERT_FALSE(big.ok());
  EXPECT_NE(big.status().message().find("plane_decode_failed"), std::string::npos)
      << big.status().message();
}

TEST(Bitstream, StreamingReaderMatchesWholeStreamReadInAnyPieces) {
  std::vector<AccessUnit> units;
  for (int i = 0; i < 4; ++i) units.push_back(make_unit(20, 10, 2, i, i));
  StreamOptions o;
  o.header_interval = 2;
  const auto bytes = write_units(units, o);
  for (std::size_t piece : {1u, 7u, 100u, 4096u}) {
    StreamReader reader;
    std::vector<DecodedUnit> got;
    for (std::size_t at = 0; at < bytes.size(); at += piece) {
      reader.push(std::span(bytes).subspan(at, std::min(piece, bytes.size() - at)));
      while (auto u = reader.next()) got.push_back(std::move(*u));
    }
    reader.close();
    while (auto u = reader.next()) got.push_back(std::move(*u));
    EXPECT_TRUE(reader.errors().empty());
    ASSERT_EQ(got.size(), 4u) << piece;
    for (int i = 0; i < 4; ++i) EXPECT_EQ(got[i].unit.views[1].texture, units[i].views[1].texture);
  }
}

TEST(Bitstream, TuningInMidStreamStartsAtTheNextStreamHeader) {
  std::vector<AccessUnit> units;
  for (int i = 0; i < 6; ++i) units.push_back(make_unit(20, 10, 1, i, i));
  StreamOptions o;
  o.header_interval = 3;
  const auto bytes = write_units(units, o);
  StreamReader reader({}, StartMode::kMidStream);
  reader.push(std::span(bytes).subspan(bytes.size() / 5));  // inside unit 1
  reader.close();
  std::vector<std::uint64_t> indices;
  while (auto u = reader.next()) indices.push_back(u->unit.index);
  EXPECT_TRUE(reader.errors().empty());
  EXPECT_EQ(indices, (std::vector<std::uint64_t>{3, 4, 5}));
}

TEST(Bitstream, UnknownAncillaryChunksAreSkippedAndCriticalOnesRefused) {
  const auto bytes = write_units({make_unit(16, 12, 1, 0, 0), make_unit(16, 12, 1, 1, 1)});
  EditableStream s = EditableStream::split(bytes);
  conformance::EditableChunk extra;
  extra.type = {'x', 't', 'r', 'a'};
  extra.payload = {1, 2, 3};
  s.chunks.insert(s.chunks.begin() + s.find("TXTR"), extra);
  s.fix_unit_sizes();
  Result<DecodedStream> ok = read_stream(s.join());
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok->units.size(), 2u);
  EXPECT_TRUE(ok->errors.empty());
  s.chunks[s.find("xtra")].type = {'X', 't', 'r', 'a'};
  Result<DecodedStream> bad = read_stream(s.join());
  ASSERT_TRUE(bad.ok());
  ASSERT_EQ(bad->units.size(), 1u);  // the second unit still decodes
  EXPECT_EQ(bad->units[0].index, 1u);
  ASSERT_EQ(bad->errors.size(), 1u);
  EXPECT_EQ(bad->errors[0].id, StreamErrorId::kUnknownCriticalChunk);
  EXPECT_EQ(bad->errors[0].offset, s.offset_of(s.find("Xtra")));
}

TEST(Bitstream, UnknownMajorVersionIsRefusedAndHigherMinorAccepted) {
  EditableStream s = EditableStream::split(write_units({make_unit(16, 12, 1, 0, 0)}));
  auto& shdr = s.chunks[s.find("SHDR")].payload;
  shdr[1] = 3;  // version 1.3 may append fields
  shdr.push_back(0xAB);
  EXPECT_TRUE(read_stream(s.join()).ok());
  shdr[0] = 2;
  Result<DecodedStream> r = read_stream(s.join());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kUnsupportedVersion);
}

}  // namespace
}  // namespace stereocast
