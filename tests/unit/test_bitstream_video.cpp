// The video profile (spec §13): a synthetic sequence through HEVC and back, random access from
// any byte, damage that costs exactly the pictures predicted from it, and the writer's checks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>

#include "../support/stream_units.h"
#include "stereocast/bitstream.h"
#include "stereocast/synth_sequence.h"
#include "video_planes.h"

namespace stereocast {
namespace {

constexpr int kWidth = 192, kHeight = 128;

// `frames` units of the moving boxes, both views, at 25 units/s.
std::vector<AccessUnit> sequence_units(int frames, int width = kWidth, int height = kHeight) {
  const synth::Sequence seq = synth::make_sequence("boxes", {}).value();
  std::vector<AccessUnit> units;
  for (int f = 0; f < frames; ++f) {
    const synth::Scene scene = synth::scene_at(seq, f);
    const synth::Rig rig = synth::default_rig(seq.scene, width, height);
    AccessUnit u;
    u.index = std::uint64_t(f);
    u.timestamp = f * 3600;
    for (const auto& [name, view] : {std::pair{"left", rig.left}, {"right", rig.right}}) {
      synth::Rendering r = synth::render(scene, view);
      u.views.push_back({name, view, std::move(r.colour), std::move(r.delta), {}});
    }
    units.push_back(std::move(u));
  }
  return units;
}

VideoOptions small_video(double gop_seconds = 0.2) {
  VideoOptions v;
  v.frame_rate = 25;
  v.gop_seconds = gop_seconds;  // 5 units a period
  v.quality = 20;
  v.preset = "ultrafast";
  return v;
}

std::vector<std::uint8_t> video_stream(const std::vector<AccessUnit>& units, VideoOptions v) {
  StreamOptions o;
  o.video = v;
  StreamWriter w(o);
  for (const AccessUnit& u : units) EXPECT_TRUE(w.add(u).ok());
  std::vector<std::uint8_t> bytes = w.finish();
  EXPECT_TRUE(w.status().ok()) << w.status().message();
  return bytes;
}

// The texture as 8-bit 4:2:0 can hold it: the writer's conversion and the normative way back,
// without the codec (the procedural textures' saturated pixel noise loses ~3 dB to 4:2:0 alone).
Image through_yuv420(const Image& in) {
  Image out(in.width(), in.height(), 3);
  bitstream_internal::picture_to_texture(bitstream_internal::texture_to_picture(in), out);
  return out;
}

double psnr(const Image& a, const Image& b) {
  double se = 0;
  for (std::size_t i = 0; i < a.size(); ++i) se += std::pow(a.data()[i] - b.data()[i], 2);
  return 10 * std::log10(255.0 * 255.0 * double(a.size()) / std::max(se, 1e-9));
}

TEST(BitstreamVideo, ASequenceDecodesWithRandomAccessUnitsAtItsPeriods) {
  const std::vector<AccessUnit> units = sequence_units(12);
  const std::vector<std::uint8_t> bytes = video_stream(units, small_video());
  const DecodedStream s = read_stream(bytes).value();
  ASSERT_TRUE(s.errors.empty()) << s.errors[0].message;
  ASSERT_EQ(s.units.size(), units.size());
  EXPECT_EQ(s.header->profile, kProfileVideo);
  for (std::size_t u = 0; u < units.size(); ++u) {
    EXPECT_EQ(s.unit_info[u].random_access, u % 5 == 0) << u;
    EXPECT_EQ(s.unit_info[u].has_stream_header, u % 5 == 0) << u;
    EXPECT_EQ(s.units[u].index, units[u].index);
    for (std::size_t v = 0; v < 2; ++v) {
      const ReferenceView& got = s.units[u].views[v];
      const ReferenceView& want = units[u].views[v];
      EXPECT_EQ(s.unit_info[u].views[v].texture_coding, TextureCoding::kVideo);
      EXPECT_GT(psnr(got.texture, through_yuv420(want.texture)), 33.0)
          << "unit " << u << " v " << v;
      EXPECT_GT(psnr(got.texture, want.texture), 28.0) << "unit " << u << " view " << v;
      // δ: codes of range/1023; most samples within 3 codes, a mean of a few at depth edges.
      const double step = s.unit_info[u].views[v].delta_step;
      double err = 0;
      std::size_t known = 0, within_a_code = 0;  // within 3 codes
      for (std::size_t i = 0; i < want.delta.size(); ++i) {
        const float a = want.delta.data()[i], b = got.delta.data()[i];
        EXPECT_EQ(std::isnan(a), std::isnan(b));
        if (std::isnan(a) || std::isnan(b)) continue;
        err += std::abs(double(a) - double(b));
        within_a_code += std::abs(double(a) - double(b)) <= 3.01 * step;
        ++known;
      }
      EXPECT_LT(err / double(known), 6 * step) << "unit " << u << " view " << v;
      EXPECT_GT(double(within_a_code), 0.8 * double(known)) << "unit " << u << " view " << v;
    }
  }
}

TEST(BitstreamVideo, OddSizesCodeAPaddedPictureAndDecodeToTheView) {
  const std::vector<AccessUnit> units = sequence_units(3, 45, 37);
  const DecodedStream s = read_stream(video_stream(units, small_video()), {}, true).value();
  ASSERT_EQ(s.units.size(), 3u);
  EXPECT_EQ(s.units[0].views[0].texture.width(), 45);
  EXPECT_EQ(s.units[0].views[0].texture.height(), 37);
  // The picture as the HEVC decoder output it, padded to 64x64: 8-bit 4:2:0, 10-bit 4:0:0.
  EXPECT_EQ(s.unit_info[0].views[0].texture_picture.size(), 64u * 64 + 2 * 32 * 32);
  EXPECT_EQ(s.unit_info[0].views[0].delta_picture.size(), 64u * 64 * 2);
  const std::vector<AccessUnit> wide = sequence_units(2, 131, 67);
  const DecodedStream w = read_stream(video_stream(wide, small_video()), {}, true).value();
  ASSERT_EQ(w.units.size(), 2u);
  EXPECT_EQ(w.unit_info[1].views[0].texture_picture.size(), 132u * 68 + 2 * 66 * 34);
  EXPECT_GT(psnr(s.units[2].views[1].texture, through_yuv420(units[2].views[1].texture)), 30.0);
}

// A receiver that starts anywhere shows, from the next random-access unit on, exactly what one
// that started at the beginning shows.
TEST(BitstreamVideo, TuningInAtAnyByteDecodesFromTheNextRandomAccessUnit) {
  const std::vector<std::uint8_t> bytes = video_stream(sequence_units(12), small_video());
  const DecodedStream whole = read_stream(bytes).value();
  for (std::size_t start = 1; start < bytes.size(); start += bytes.size() / 37) {
    StreamReader r({}, StartMode::kMidStream);
    r.push({bytes.data() + start, bytes.size() - start});
    r.close();
    std::vector<DecodedUnit> got;
    while (auto u = r.next()) got.push_back(std::move(*u));
    EXPECT_TRUE(r.errors().empty()) << "from byte " << start << ": " << r.errors()[0].message;
    // Past the last random-access unit's first byte nothing can be shown.
    if (start > whole.unit_info[10].offset) {
      EXPECT_TRUE(got.empty()) << start;
      continue;
    }
    ASSERT_FALSE(got.empty()) << start;
    EXPECT_TRUE(got.front().info.random_access) << start;
    const std::uint64_t first = got.front().unit.index;
    EXPECT_EQ(first % 5, 0u);
    EXPECT_EQ(got.size(), 12 - first) << start;
    for (const DecodedUnit& u : got)
      for (std::size_t v = 0; v < 2; ++v) {
        EXPECT_EQ(u.unit.views[v].texture, whole.units[u.unit.index].views[v].texture);
        EXPECT_EQ(std::memcmp(u.unit.views[v].delta.data(),
                              whole.units[u.unit.index].views[v].delta.data(),
                              u.unit.views[v].delta.size() * 4),
                  0);
      }
  }
}

// Damage to one coded picture costs the units predicted from it up to the next random-access
// unit, each reported by index; the rest decode as if nothing had happened.
TEST(BitstreamVideo, DamageCostsThePredictedUnitsUpToTheNextRandomAccessUnit) {
  std::vector<std::uint8_t> bytes = video_stream(sequence_units(12), small_video());
  const DecodedStream whole = read_stream(bytes).value();
  // A byte inside unit 6's first TXTR payload.
  const ChunkInfo* txtr = nullptr;
  for (const ChunkInfo& c : whole.unit_info[6].chunks)
    if (c.type == "TXTR") {
      txtr = &c;
      break;
    }
  ASSERT_NE(txtr, nullptr);
  bytes[txtr->offset + 8 + 10] ^= 0x40;
  const DecodedStream s = read_stream(bytes).value();
  std::vector<std::uint64_t> indices;
  for (const AccessUnit& u : s.units) indices.push_back(u.index);
  EXPECT_EQ(indices, (std::vector<std::uint64_t>{0, 1, 2, 3, 4, 5, 10, 11}));
  ASSERT_EQ(s.errors.size(), 4u);
  EXPECT_EQ(s.errors[0].id, StreamErrorId::kChunkCrcMismatch);
  for (std::size_t k = 1; k < 4; ++k) {
    EXPECT_EQ(s.errors[k].id, StreamErrorId::kReferenceLost);
    EXPECT_NE(s.errors[k].message.find("unit " + std::to_string(6 + k) + " "), std::string::npos)
        << s.errors[k].message;
  }
  for (std::size_t i = 0; i < s.units.size(); ++i)
    EXPECT_EQ(s.units[i].views[0].texture, whole.units[indices[i]].views[0].texture);
}

// A receiver that gives each unit's planes back (StreamReader::recycle) decodes the next
// ones into them, pictures reused likewise: the planes are exactly those of a reader that
// allocates afresh, whatever the planes held.
TEST(BitstreamVideo, RecycledPlanesDecodeToTheSamePlanes) {
  testing::expect_recycled_planes_decode_alike(video_stream(sequence_units(8), small_video()));
}

TEST(BitstreamVideo, AllIntraMakesEveryUnitARandomAccessUnit) {
  const DecodedStream s = read_stream(video_stream(sequence_units(4), small_video(0))).value();
  ASSERT_EQ(s.units.size(), 4u);
  for (const UnitInfo& i : s.unit_info) EXPECT_TRUE(i.random_access);
}

TEST(BitstreamVideo, TheWriterRefusesWhatTheProfileCannotCarry) {
  std::vector<AccessUnit> units = sequence_units(2);
  StreamOptions o;
  o.video = small_video();
  {
    StreamWriter w(o);
    ASSERT_TRUE(w.add(units[0]).ok());
    units[1].index = 5;  // indices count up by one
    EXPECT_EQ(w.add(units[1]).code(), ErrorCode::kInvalidArgument);
  }
  using Edit = std::function<void(VideoOptions&)>;
  for (const Edit& bad : {Edit([](VideoOptions& v) { v.quality = 52; }),
                          Edit([](VideoOptions& v) { v.gop_seconds = -1; }),
                          Edit([](VideoOptions& v) { v.bitrate = -5; }),
                          Edit([](VideoOptions& v) { v.preset = "warp"; })}) {
    StreamOptions b = o;
    bad(*b.video);
    StreamWriter w(b);
    EXPECT_EQ(w.add(units[0]).code(), ErrorCode::kInvalidArgument);
  }
}

// The normative conversion of spec §13.5 brings the writer's colours back closely: it is the
// inverse of the writer's matrix, up to 4:2:0 and rounding.
TEST(BitstreamVideo, ColourConversionRoundTripsFlatColours) {
  using namespace bitstream_internal;
  for (const std::array<int, 3> rgb :
       {std::array{0, 0, 0}, {255, 255, 255}, {200, 30, 90}, {12, 180, 240}, {128, 128, 128}}) {
    Image in(8, 6, 3);
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 8; ++x)
        for (int c = 0; c < 3; ++c) in.at(x, y, c) = static_cast<std::uint8_t>(rgb[c]);
    Image out(8, 6, 3);
    picture_to_texture(texture_to_picture(in), out);
    for (std::size_t i = 0; i < in.size(); ++i)
      EXPECT_NEAR(int(out.data()[i]), int(in.data()[i]), 2) << rgb[0] << "," << rgb[1];
  }
}

}  // namespace
}  // namespace stereocast

namespace stereocast {
namespace {

// Live output: what take() hands out unit by unit, and finish() the rest, is the stream
// finish() alone makes.
TEST(BitstreamVideo, TakingBytesAsTheyAreReadyGivesTheSameStream) {
  const std::vector<AccessUnit> units = sequence_units(12);
  for (const bool video : {false, true}) {
    StreamOptions o;
    if (video) {
      o.video = small_video();
      o.video->threads = 1;  // x265 is deterministic on one thread
    }
    StreamWriter whole(o), live(o);
    std::vector<std::uint8_t> taken;
    std::size_t pieces = 0;
    for (const AccessUnit& u : units) {
      ASSERT_TRUE(whole.add(u).ok());
      ASSERT_TRUE(live.add(u).ok());
      const std::vector<std::uint8_t> piece = live.take();
      pieces += !piece.empty();
      taken.insert(taken.end(), piece.begin(), piece.end());
    }
    const std::vector<std::uint8_t> rest = live.finish();
    taken.insert(taken.end(), rest.begin(), rest.end());
    EXPECT_EQ(taken, whole.finish()) << (video ? "video" : "intra");
    EXPECT_GE(pieces, video ? 2u : units.size());  // the video profile lags by its periods
    // A unit larger than the header already sent cannot join the stream.
    StreamWriter w(o);
    ASSERT_TRUE(w.add(units[0]).ok());
    (void)w.take();
    AccessUnit big = sequence_units(1, kWidth * 2, kHeight)[0];
    big.index = 1;
    EXPECT_EQ(w.add(big).code(), ErrorCode::kInvalidArgument);
  }
}

}  // namespace
}  // namespace stereocast
