// Occlusion layers (spec/bitstream.md §8.2) through the stream and the receiver: what the
// writer accepts, what the reader returns or ignores, and what a synthesis shows with them.
#include <gtest/gtest.h>

#include <cmath>

#include "stereocast/bitstream.h"
#include "stereocast/composite.h"
#include "stereocast/plane_digest.h"
#include "stereocast/synth.h"
#include "stereocast/unit_references.h"

namespace stereocast {
namespace {

// The boxes scene from the default rig, each view with the layer a producer who knows the
// scene would send: the background (the wall and the floor alone) wherever the main planes
// show something nearer. Exact, so that the tests judge the format and the receiver, not how
// an encoder estimates a layer.
struct LayeredScene {
  synth::Scene scene, background;
  AccessUnit unit;
};

LayeredScene layered_scene(int width, int height) {
  LayeredScene s;
  s.scene = synth::make_scene("boxes").value();
  s.background = s.scene;
  s.background.surfaces.resize(2);  // the back wall and the floor
  const synth::Rig rig = synth::default_rig(s.scene, width, height);
  for (const auto& [name, view] : {std::pair{"left", rig.left}, {"right", rig.right}}) {
    synth::Rendering main = synth::render(s.scene, view);
    synth::Rendering behind = synth::render(s.background, view);
    OcclusionLayer layer{std::move(behind.colour), std::move(behind.delta)};
    for (std::size_t i = 0; i < layer.delta.size(); ++i)
      if (!(layer.delta.data()[i] < 0.98f * main.delta.data()[i]))
        layer.delta.data()[i] = kUnknownDelta;
    s.unit.views.push_back(
        {name, view, std::move(main.colour), std::move(main.delta), {}, std::move(layer)});
  }
  return s;
}

std::size_t present(const DeltaMap& d) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < d.size(); ++i) n += !std::isnan(d.data()[i]);
  return n;
}

TEST(OcclusionLayerStream, RoundTripsWithinTheDeltaStepAndColoursExactly) {
  const LayeredScene s = layered_scene(96, 64);
  StreamOptions options;
  options.delta_step = 1e-4;
  StreamWriter writer(options);
  ASSERT_TRUE(writer.add(s.unit).ok());
  const DecodedStream read = read_stream(writer.finish()).value();
  ASSERT_TRUE(read.errors.empty());
  ASSERT_EQ(read.units.size(), 1u);
  for (std::size_t v = 0; v < 2; ++v) {
    const OcclusionLayer& sent = *s.unit.views[v].occlusion;
    ASSERT_TRUE(read.units[0].views[v].occlusion.has_value());
    const OcclusionLayer& got = *read.units[0].views[v].occlusion;
    EXPECT_EQ(read.unit_info[0].views[v].occlusion_samples, present(sent.delta));
    EXPECT_GT(present(sent.delta), 500u);
    for (std::size_t i = 0; i < sent.delta.size(); ++i) {
      const float d = sent.delta.data()[i];
      ASSERT_EQ(std::isnan(d), std::isnan(got.delta.data()[i])) << i;
      if (std::isnan(d)) continue;
      EXPECT_NEAR(got.delta.data()[i], d, 0.5e-4 + 1e-6) << i;
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(got.colour.data()[3 * i + std::size_t(c)],
                  sent.colour.data()[3 * i + std::size_t(c)]);
    }
  }
  // The log has one line per layer, after its view's (spec §9.2).
  const std::string log = unit_log_lines(read.units[0], read.unit_info[0]);
  EXPECT_NE(log.find("\noccl 0 "), std::string::npos);
  EXPECT_NE(log.find("\noccl 1 "), std::string::npos);
}

TEST(OcclusionLayerStream, TheVideoProfileCarriesItLosslessly) {
  const LayeredScene s = layered_scene(64, 64);
  StreamOptions options;
  options.video = VideoOptions{};
  options.video->threads = 1;
  options.video->preset = "ultrafast";
  StreamWriter writer(options);
  ASSERT_TRUE(writer.add(s.unit).ok());
  const std::vector<std::uint8_t> bytes = writer.finish();
  ASSERT_TRUE(writer.status().ok()) << writer.status().to_string();
  const DecodedStream read = read_stream(bytes).value();
  ASSERT_TRUE(read.errors.empty());
  for (std::size_t v = 0; v < 2; ++v) {
    ASSERT_TRUE(read.units[0].views[v].occlusion.has_value()) << v;
    const OcclusionLayer& got = *read.units[0].views[v].occlusion;
    const OcclusionLayer& sent = *s.unit.views[v].occlusion;
    for (std::size_t i = 0; i < sent.delta.size(); ++i) {
      ASSERT_EQ(std::isnan(sent.delta.data()[i]), std::isnan(got.delta.data()[i])) << i;
      if (std::isnan(sent.delta.data()[i])) continue;
      for (std::size_t c = 0; c < 3; ++c)
        ASSERT_EQ(got.colour.data()[3 * i + c], sent.colour.data()[3 * i + c]) << i;
    }
  }
}

TEST(OcclusionLayerStream, TheWriterRefusesALayerInFrontOrOfAnotherSize) {
  LayeredScene s = layered_scene(48, 32);
  AccessUnit front = s.unit;
  OcclusionLayer& layer = *front.views[1].occlusion;
  std::size_t i = 0;
  while (std::isnan(layer.delta.data()[i])) ++i;
  layer.delta.data()[i] = 2 * front.views[1].delta.data()[i];
  StreamWriter w1{StreamOptions{}};
  const Status refused = w1.add(front);
  EXPECT_EQ(refused.code(), ErrorCode::kInvalidArgument);
  EXPECT_NE(refused.message().find("in front of the view's surface"), std::string::npos);

  AccessUnit small = s.unit;
  small.views[0].occlusion->delta = DeltaMap(47, 32, 1, kUnknownDelta);
  StreamWriter w2{StreamOptions{}};
  EXPECT_EQ(w2.add(small).code(), ErrorCode::kSizeMismatch);
}

// `bytes` with byte `at_payload` of the first occl's payload XORed with `flip` and the chunk's
// CRC fixed (CRC-32 of type and payload, spec §3.1), as a hostile writer would; `offset` gets
// the chunk's.
std::vector<std::uint8_t> with_occl_byte_flipped(std::vector<std::uint8_t> bytes,
                                                 std::size_t at_payload, std::uint8_t flip,
                                                 std::uint64_t& offset) {
  const DecodedStream clean = read_stream(bytes).value();
  std::uint64_t at = 0, length = 0;
  for (const ChunkInfo& c : clean.unit_info[0].chunks)
    if (c.type == "occl" && at == 0) at = c.offset, length = c.length;
  EXPECT_GT(at, 0u);
  bytes[at + 8 + at_payload] ^= flip;
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::uint64_t k = at + 4; k < at + 8 + length; ++k) {
    crc ^= bytes[k];
    for (int b = 0; b < 8; ++b) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  crc ^= 0xFFFFFFFFu;
  for (int k = 0; k < 4; ++k)
    bytes[at + 8 + length + std::uint64_t(k)] = static_cast<std::uint8_t>(crc >> (24 - 8 * k));
  offset = at;
  return bytes;
}

TEST(OcclusionLayerStream, ADamagedLayerIsIgnoredAndTheUnitStillDecodes) {
  const LayeredScene s = layered_scene(48, 32);
  StreamWriter writer{StreamOptions{}};
  ASSERT_TRUE(writer.add(s.unit).ok());
  const std::vector<std::uint8_t> bytes = writer.finish();
  const DecodedStream clean = read_stream(bytes).value();
  // A byte of the zstd frame; the coding field (an unknown coding); a reserved byte.
  for (const auto& [where, why] :
       {std::pair<std::size_t, const char*>{30, "zstd"}, {0, "occl coding 1"}, {2, "reserved"}}) {
    std::uint64_t at = 0;
    const DecodedStream damaged = read_stream(with_occl_byte_flipped(bytes, where, 1, at)).value();
    EXPECT_TRUE(damaged.errors.empty());
    ASSERT_EQ(damaged.units.size(), 1u);
    EXPECT_FALSE(damaged.units[0].views[0].occlusion.has_value()) << why;
    EXPECT_TRUE(damaged.units[0].views[1].occlusion.has_value()) << why;
    EXPECT_EQ(damaged.units[0].views[0].texture, clean.units[0].views[0].texture);
    ASSERT_EQ(damaged.unit_info[0].notes.size(), 1u) << why;
    const std::string& note = damaged.unit_info[0].notes[0];
    EXPECT_NE(note.find("occl at byte " + std::to_string(at)), std::string::npos) << note;
    EXPECT_NE(note.find(why), std::string::npos) << note;
  }
}

// A head to the right of the pair and nearer the scene sees background that both references
// see only behind the boxes: the layers fill it with the background's own colours, and leave
// alone every pixel a main plane covers.
TEST(OcclusionLayerStream, TheReceiverFillsDisocclusionsFromTheLayers) {
  const int w = 160, h = 108;
  const LayeredScene s = layered_scene(w, h);
  AccessUnit plain = s.unit;
  for (ReferenceView& rv : plain.views) rv.occlusion.reset();
  const UnitReferences with = prepare_references(s.unit, false).value();
  const UnitReferences without = prepare_references(plain, false).value();
  const View eye = View::pinhole(w, h, w, Vec3{2.2, 0.3, 0.5}).value();
  const synth::Rendering truth = synth::render(s.scene, eye);
  // Disoccluded: background the eye sees, hidden from both references by a box, inside the
  // image of one of them.
  Mask disoccluded(w, h);
  {
    const View& left = with.references[0].view();
    const View& right = with.references[1].view();
    const Mask seen_l = synth::visible_from(s.scene, eye, left);
    const Mask seen_r = synth::visible_from(s.scene, eye, right);
    const Mask bare_l = synth::visible_from(s.background, eye, left);
    const Mask bare_r = synth::visible_from(s.background, eye, right);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        disoccluded.at(x, y) = truth.surface.at(x, y) >= 0 && truth.surface.at(x, y) < 2 &&
                               !seen_l.at(x, y) && !seen_r.at(x, y) &&
                               (bare_l.at(x, y) || bare_r.at(x, y));
  }
  const auto synthesize = [&](const UnitReferences& refs) {
    std::vector<const Reference*> list;
    for (const Reference& r : refs.references) list.push_back(&r);
    WarpedImage out;
    SynthesisScratch scratch;
    synthesize_view(list, eye, SynthesisOptions{}, out, scratch);
    return out;
  };
  const WarpedImage a = synthesize(without), b = synthesize(with);
  double err_a = 0, err_b = 0;
  std::size_t n = 0, holes_a = 0, holes_b = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!disoccluded.at(x, y)) continue;
      ++n;
      holes_a += a.holes.at(x, y);
      holes_b += b.holes.at(x, y);
      for (int c = 0; c < 3; ++c) {
        const double t = truth.colour.at(x, y, c);
        err_a += std::pow(a.colour.at(x, y, c) - t, 2);
        err_b += std::pow(b.colour.at(x, y, c) - t, 2);
      }
    }
  ASSERT_GT(n, 300u);  // the pose does disocclude
  EXPECT_GT(holes_a, n * 8 / 10);
  EXPECT_LT(holes_b, n / 10);
  const double psnr_a = 10 * std::log10(255.0 * 255.0 * 3 * double(n) / err_a);
  const double psnr_b = 10 * std::log10(255.0 * 255.0 * 3 * double(n) / err_b);
  EXPECT_GT(psnr_b, psnr_a + 3.0) << psnr_a << " -> " << psnr_b;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (!a.holes.at(x, y)) {
        ASSERT_EQ(a.colour.at(x, y, 0), b.colour.at(x, y, 0));
      }
}

}  // namespace
}  // namespace stereocast
