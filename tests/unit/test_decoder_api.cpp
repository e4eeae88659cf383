// The Decoder, the receiver's entry point: incremental input, damage, timeline, and that it
// renders what the plain synthesis of the same references renders.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "stereocast/decoder.h"
#include "stereocast/synth.h"

namespace stereocast {
namespace {

// A stream of `units` units of the occluders pair at 25 frames/s.
std::vector<std::uint8_t> pair_stream(int units, int width = 160, int height = 120) {
  const synth::Scene scene = synth::make_scene("occluders").value();
  const synth::Rig rig = synth::default_rig(scene, width, height);
  StreamWriter writer{StreamOptions{}};
  for (int u = 0; u < units; ++u) {
    AccessUnit unit;
    unit.index = std::uint64_t(u);
    unit.timestamp = u * 3600;  // 1/25 s in 1/90000 s ticks
    for (const auto& [name, view] : {std::pair{"left", rig.left}, {"right", rig.right}}) {
      synth::Rendering r = synth::render(scene, view);
      unit.views.push_back({name, view, std::move(r.colour), std::move(r.delta), {}});
    }
    EXPECT_TRUE(writer.add(unit).ok());
  }
  return writer.finish();
}

View middle_camera(int width = 160, int height = 120) {
  const synth::Scene scene = synth::make_scene("occluders").value();
  const synth::Rig rig = synth::default_rig(scene, width, height);
  return View::from_p((rig.left.C() + rig.right.C()) * 0.5, rig.left.P(), width, height).value();
}

// With two threads or more the Decoder decodes the next unit while the current one renders:
// what it hands out, and when, must not change.
class DecoderThreads : public ::testing::TestWithParam<int> {
 protected:
  static DecoderOptions options() {
    DecoderOptions o;
    o.threads = GetParam();
    return o;
  }
};
INSTANTIATE_TEST_SUITE_P(OneAndTwo, DecoderThreads, ::testing::Values(1, 2),
                         [](const auto& p) { return "threads_" + std::to_string(p.param); });

TEST_P(DecoderThreads, AUnitDecodesAsSoonAsItsLastByteIsIn) {
  const std::vector<std::uint8_t> bytes = pair_stream(2);
  Decoder decoder(options());
  // Every byte but the last: the first unit is complete, the second is not.
  decoder.push({bytes.data(), bytes.size() - 1});
  ASSERT_TRUE(decoder.next_unit().value());
  EXPECT_EQ(decoder.unit_position(), 0u);
  EXPECT_FALSE(decoder.next_unit().value()) << "the second unit is not complete yet";
  EXPECT_FALSE(decoder.done());
  decoder.push({bytes.data() + bytes.size() - 1, 1});
  decoder.close();
  ASSERT_TRUE(decoder.next_unit().value());
  EXPECT_EQ(decoder.unit_position(), 1u);
  EXPECT_NEAR(decoder.unit_seconds(), 0.04, 1e-9);
  EXPECT_FALSE(decoder.next_unit().value());
  EXPECT_TRUE(decoder.done());
  EXPECT_TRUE(decoder.take_errors().empty());
}

TEST(DecoderApi, RendersWhatThePlainSynthesisRendersWithTheUnitsExposure) {
  const std::vector<std::uint8_t> bytes = pair_stream(1);
  DecoderOptions options;
  options.threads = 2;
  Decoder decoder(options);
  decoder.push(bytes);
  decoder.close();
  ASSERT_TRUE(decoder.next_unit().value());
  const View desired[] = {middle_camera(), middle_camera()};
  WarpedImage out[2];
  decoder.render(desired, out);

  DecodedStream stream = read_stream(bytes).value();
  UnitReferences refs = prepare_references(std::move(stream.units.front())).value();
  SynthesisOptions plain;
  plain.exposure = refs.exposure;
  const Reference* pointers[] = {&refs.references[0], &refs.references[1]};
  WarpedImage expected;
  SynthesisScratch scratch;
  synthesize_view(pointers, desired[0], plain, expected, scratch);
  EXPECT_EQ(out[0].colour.size(), expected.colour.size());
  EXPECT_TRUE(std::equal(out[0].colour.data(), out[0].colour.data() + out[0].colour.size(),
                         expected.colour.data()));
  EXPECT_TRUE(std::equal(out[1].colour.data(), out[1].colour.data() + out[1].colour.size(),
                         expected.colour.data()))
      << "the same view on the other thread";
}

TEST_P(DecoderThreads, ADamagedUnitCostsOnlyItselfAndIsReported) {
  std::vector<std::uint8_t> bytes = pair_stream(3);
  // Flip a byte in the middle of the stream: the unit holding it is lost.
  bytes[bytes.size() / 2] ^= 0x5A;
  Decoder decoder(options());
  decoder.push(bytes);
  decoder.close();
  int units = 0;
  while (decoder.next_unit().value()) ++units;
  EXPECT_EQ(units, 2);
  const std::vector<StreamError> errors = decoder.take_errors();
  ASSERT_FALSE(errors.empty());
  EXPECT_TRUE(decoder.take_errors().empty()) << "errors are handed out once";
}

TEST(DecoderApi, DecodingAheadChangesNoUnitErrorOrImage) {
  std::vector<std::uint8_t> bytes = pair_stream(5);
  bytes[bytes.size() / 2] ^= 0x5A;  // one unit lost on the way
  const View desired[] = {middle_camera()};
  struct Seen {
    std::vector<std::uint64_t> indices;
    std::vector<std::pair<int, std::uint64_t>> errors;  // id, offset
    std::vector<std::vector<std::uint8_t>> images;
  };
  const auto play = [&](int threads) {
    DecoderOptions o;
    o.threads = threads;
    Decoder decoder(o);
    Seen seen;
    const auto take_errors = [&] {
      for (const StreamError& e : decoder.take_errors())
        seen.errors.emplace_back(int(e.id), e.offset);
    };
    // Pushed in pieces of 997 bytes, each unit taken as soon as it is in.
    for (std::size_t at = 0; at < bytes.size(); at += 997) {
      decoder.push({bytes.data() + at, std::min<std::size_t>(997, bytes.size() - at)});
      while (decoder.next_unit().value()) {
        seen.indices.push_back(decoder.unit().index);
        WarpedImage out[1];
        decoder.render(desired, out);
        seen.images.emplace_back(out[0].colour.data(), out[0].colour.data() + out[0].colour.size());
        take_errors();
      }
    }
    decoder.close();
    while (decoder.next_unit().value()) seen.indices.push_back(decoder.unit().index);
    EXPECT_TRUE(decoder.done());
    take_errors();
    return seen;
  };
  const Seen one = play(1), two = play(2);
  EXPECT_EQ(one.indices.size(), 4u) << "one of the five units is damaged";
  EXPECT_FALSE(one.errors.empty());
  EXPECT_EQ(one.indices, two.indices);
  EXPECT_EQ(one.errors, two.errors);
  EXPECT_TRUE(one.images == two.images);
}

TEST(DecoderApi, AWholeStreamInMemoryOpensAtItsFirstUnitOrNamesItsDamage) {
  std::vector<std::uint8_t> bytes = pair_stream(2);
  const Result<Decoder> whole = Decoder::of_whole_stream(bytes);
  ASSERT_TRUE(whole.ok()) << whole.status().message();
  EXPECT_TRUE(whole->has_unit());
  EXPECT_EQ(whole->unit_position(), 0u);

  bytes[bytes.size() / 4] ^= 0x5A;  // inside the first unit
  const Result<Decoder> damaged = Decoder::of_whole_stream(bytes);
  ASSERT_FALSE(damaged.ok());
  EXPECT_EQ(damaged.status().code(), ErrorCode::kCorruptStream);
  EXPECT_NE(damaged.status().message().find("damaged at byte"), std::string::npos)
      << damaged.status().message();

  const std::vector<std::uint8_t> header_only(bytes.begin(), bytes.begin() + 16);
  EXPECT_FALSE(Decoder::of_whole_stream(header_only).ok());
}

TEST_P(DecoderThreads, StreamsOneAfterAnotherMakeOneTimeline) {
  std::vector<std::uint8_t> bytes = pair_stream(2);
  const std::vector<std::uint8_t> second = pair_stream(2);
  bytes.insert(bytes.end(), second.begin(), second.end());
  Decoder decoder(options());
  decoder.push(bytes);
  decoder.close();
  std::vector<double> times;
  while (decoder.next_unit().value()) times.push_back(decoder.unit_seconds());
  ASSERT_EQ(times.size(), 4u);
  // The second stream's clock restarts at 0: it is shifted to follow the first.
  EXPECT_NEAR(times[2], 0.08, 1e-9);
  EXPECT_NEAR(times[3], 0.12, 1e-9);
}

TEST_P(DecoderThreads, AdvanceToTakesTheLatestUnitNotAfterTheTime) {
  const std::vector<std::uint8_t> bytes = pair_stream(3);
  Decoder decoder(options());
  decoder.push(bytes);
  decoder.close();
  ASSERT_TRUE(decoder.advance_to(-1.0).value());
  EXPECT_EQ(decoder.unit_position(), 0u) << "the first unit for times before it";
  ASSERT_TRUE(decoder.advance_to(0.05).value());
  EXPECT_EQ(decoder.unit_position(), 1u);
  ASSERT_TRUE(decoder.advance_to(10).value());
  EXPECT_EQ(decoder.unit_position(), 2u);
}

TEST(DecoderApi, EyesOfAPoseBehindTheScreenAreAnErrorForThatPoseOnly) {
  const std::vector<std::uint8_t> bytes = pair_stream(1);
  Decoder decoder;
  decoder.push(bytes);
  decoder.close();
  ASSERT_TRUE(decoder.next_unit().value());
  const Display display = centred_display(0.531, 0.299, 160, 90, 0.6).value();
  decoder.set_display(DisplaySetup{display, std::nullopt});
  ASSERT_TRUE(decoder.placement().ok());
  Pose good, behind;
  good.p = display.nominal_eye();
  behind.p = display.nominal_eye() + display.normal() * 1.0;  // 0.4 m past the screen
  const Pose poses[] = {good, behind};
  StereoFrame frames[2];
  const std::vector<Status> result = decoder.render_eyes(poses, frames);
  EXPECT_TRUE(result[0].ok());
  EXPECT_EQ(result[1].code(), ErrorCode::kEyeBehindScreen);
  EXPECT_EQ(frames[0].left.colour.width(), 160);
  EXPECT_LT(frames[0].left.hole_fraction(), 0.5);
}

}  // namespace
}  // namespace stereocast
