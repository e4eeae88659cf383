// The declared viewing zone: carried by the stream (ignored when it does not contain the
// references), and the receiver's easing of heads that leave it.
#include <gtest/gtest.h>

#include "stereocast/decoder.h"
#include "stereocast/synth.h"
#include "stereocast/viewing_zone.h"

namespace stereocast {
namespace {

TEST(ViewingZone, EasingLeavesTheInsideAndBoundsTheOutside) {
  const ViewingZone z{{-1, -1, -1}, {1, 1, 1}};
  const Vec3 inside{0.5, -0.9, 0};
  EXPECT_EQ(ease_into_zone(inside, z, 0.1), inside);
  const Vec3 far = ease_into_zone({40, 0, -7}, z, 0.1);
  EXPECT_GT(far.x, 1.0);
  EXPECT_LE(far.x, 1.1);
  EXPECT_LT(far.z, -1.0);
  EXPECT_GE(far.z, -1.1);
  // Continuous at the edge, with slope 1 there: a small step out moves almost as far.
  const Vec3 just = ease_into_zone({1.001, 0, 0}, z, 0.1);
  EXPECT_NEAR(just.x, 1.001, 1e-5);
  // Monotonic: farther out is never eased to a nearer point.
  EXPECT_LT(ease_into_zone({1.5, 0, 0}, z, 0.1).x, ease_into_zone({2.5, 0, 0}, z, 0.1).x);
}

std::vector<std::uint8_t> stream_with_zone(const ViewingZone& zone) {
  const synth::Scene scene = synth::make_scene("boxes").value();
  const synth::Rig rig = synth::default_rig(scene, 96, 64);
  AccessUnit unit;
  for (const auto& [name, view] : {std::pair{"left", rig.left}, {"right", rig.right}}) {
    synth::Rendering r = synth::render(scene, view);
    unit.views.push_back({name, view, std::move(r.colour), std::move(r.delta), {}});
  }
  unit.zone = zone;
  StreamWriter writer{StreamOptions{}};
  EXPECT_TRUE(writer.add(unit).ok());
  return writer.finish();
}

TEST(ViewingZone, TheStreamCarriesItAndIgnoresOneThatMissesTheReferences) {
  // The default rig's centres are (0,0,0) and (1,0,0).
  const ViewingZone good{{-2, -0.5, -0.5}, {3, 0.5, 0.5}};
  const DecodedStream s = read_stream(stream_with_zone(good)).value();
  ASSERT_TRUE(s.units[0].zone.has_value());
  EXPECT_EQ(s.units[0].zone->min, good.min);
  EXPECT_EQ(s.units[0].zone->max, good.max);
  // The writer refuses a zone that leaves a reference out ...
  StreamWriter w{StreamOptions{}};
  AccessUnit u = s.units[0];
  u.zone = ViewingZone{{-2, -0.5, -0.5}, {0.5, 0.5, 0.5}};
  EXPECT_EQ(w.add(u).code(), ErrorCode::kInvalidArgument);
  // ... and a reader ignores one (it is ancillary), saying why.
  std::vector<std::uint8_t> bytes = stream_with_zone(good);
  // max.x (f64 big-endian 3.0 = 40 08 00 ..) becomes 0.5 (3F E0 ..); the CRC is then wrong,
  // so rewrite the stream instead: a zone chunk's payload starts 8 bytes after its offset.
  const DecodedStream parsed = read_stream(bytes).value();
  std::uint64_t at = 0;
  for (const ChunkInfo& c : parsed.unit_info[0].chunks)
    if (c.type == "zone") at = c.offset;
  ASSERT_GT(at, 0u);
  bytes[at + 8 + 24] = 0x3F;
  bytes[at + 8 + 25] = 0xE0;
  // Fix the chunk's CRC (CRC-32 of type and payload, as spec §3.1).
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::uint64_t i = at + 4; i < at + 8 + 48; ++i) {
    crc ^= bytes[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  crc ^= 0xFFFFFFFFu;
  for (int k = 0; k < 4; ++k)
    bytes[at + 8 + 48 + k] = static_cast<std::uint8_t>(crc >> (24 - 8 * k));
  const DecodedStream ignored = read_stream(bytes).value();
  EXPECT_TRUE(ignored.errors.empty());
  EXPECT_FALSE(ignored.units[0].zone.has_value());
  ASSERT_EQ(ignored.unit_info[0].notes.size(), 1u);
  EXPECT_NE(ignored.unit_info[0].notes[0].find("does not contain"), std::string::npos);
}

TEST(ViewingZone, TheDecoderEasesAHeadThatLeavesTheZone) {
  const ViewingZone zone{{-0.5, -0.5, -0.5}, {1.5, 0.5, 0.5}};
  const std::vector<std::uint8_t> bytes = stream_with_zone(zone);
  const DisplaySetup setup{centred_display(0.531, 0.299, 96, 64, 0.6).value(), std::nullopt};
  const auto render = [&](bool easing, const Pose& pose) {
    DecoderOptions o;
    o.zone_easing = easing;
    Decoder d(o);
    d.push(bytes);
    d.close();
    EXPECT_TRUE(d.next_unit().value());
    d.set_display(setup);
    StereoFrame f;
    EXPECT_TRUE(d.render_eyes({&pose, 1}, {&f, 1})[0].ok());
    return f;
  };
  Pose inside, outside;
  inside.p = {0, 0, 0.6};     // the nominal eye of the centred display
  outside.p = {0.5, 0, 0.6};  // half a metre to the right: scene units past the zone
  EXPECT_EQ(render(true, inside).left.colour, render(false, inside).left.colour);
  const StereoFrame eased = render(true, outside), raw = render(false, outside);
  EXPECT_NE(eased.left.colour, raw.left.colour);
  // Eased, fewer pixels need hole filling than for the head where it really is.
  EXPECT_LT(eased.left.hole_fraction(), raw.left.hole_fraction());
}

}  // namespace
}  // namespace stereocast
