// A sequence on disk is what encoders read: the files must be the frames the library
// renders, bit for bit, with the rigs they belong to and their times.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "stereocast/image_io.h"
#include "stereocast/rig_file.h"
#include "stereocast/synth_sequence_files.h"

namespace stereocast::synth {
namespace {

namespace fs = std::filesystem;

class SynthSequenceFiles : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) /
           ("stereocast_synth_sequence_" +
            std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  SequenceFiles small(std::int64_t frames) const {
    SequenceFiles files;
    files.dir = dir_.string();
    files.frames = frames;
    files.width = 64;
    files.height = 48;
    return files;
  }
  std::string at(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

Sequence moving_rig_sequence() {
  SequenceOptions options;
  options.rig_motion = true;
  options.width = 64;
  return make_sequence("occluders", options).value();
}

TEST_F(SynthSequenceFiles, HoldTheRenderersFramesTheirRigsAndTimes) {
  const Sequence sequence = moving_rig_sequence();
  SequenceFiles files = small(3);
  const View middle = View::pinhole(40, 30, 40, {0.5, 0, 0}).value();
  files.truth.push_back({"middle", middle, std::nullopt, std::nullopt});
  ASSERT_TRUE(write_sequence(sequence, files).ok());

  for (std::int64_t frame = 0; frame < 3; ++frame) {
    const std::string n = "000" + std::to_string(frame);
    const Scene scene = scene_at(sequence, frame);
    const std::vector<RigCamera> rig = rig_at(sequence, frame, 64, 48).value();
    const std::vector<RigCamera> written = read_rig_file(at("rig_" + n + ".json")).value();
    ASSERT_EQ(written.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(written[i].name, rig[i].name);
      EXPECT_LT(max_abs_difference(written[i].view.P(), rig[i].view.P()), 1e-12);
      EXPECT_LT(norm(written[i].view.C() - rig[i].view.C()), 1e-12);
      // The δ maps are the renderer's for this frame's scene, through the written camera.
      const Rendering truth = render(scene, written[i].view);
      EXPECT_EQ(read_delta(at(rig[i].name + "_delta_" + n + ".exr")).value(), truth.delta) << frame;
      EXPECT_EQ(read_image(at(rig[i].name + "_" + n + ".png")).value(), truth.colour) << frame;
    }
    // Truth cameras stay where their file puts them.
    EXPECT_EQ(read_image(at("truth/middle_" + n + ".png")).value(), render(scene, middle).colour);
  }
  EXPECT_EQ(text_of(at("rig.json")), text_of(at("rig_0000.json")));
  EXPECT_EQ(text_of(at("timestamps.csv")), "frame,timestamp_ns\n0,0\n1,40000000\n2,80000000\n");
  EXPECT_FALSE(fs::exists(at("left_0003.png")));
}

TEST_F(SynthSequenceFiles, AStaticRigHasOneRigFile) {
  SequenceOptions options;
  options.width = 64;
  ASSERT_TRUE(write_sequence(make_sequence("boxes", options).value(), small(2)).ok());
  EXPECT_TRUE(fs::exists(at("rig.json")));
  EXPECT_FALSE(fs::exists(at("rig_0000.json")));
  EXPECT_FALSE(fs::exists(at("truth")));
  // The left camera of a static rig is the default rig's (synth.h).
  const std::vector<RigCamera> rig = read_rig_file(at("rig.json")).value();
  const Rig expected = default_rig(make_scene("boxes").value(), 64, 48);
  EXPECT_LT(max_abs_difference(rig[0].view.P(), expected.left.P()), 1e-12);
  EXPECT_EQ(rig[1].view.C(), expected.right.C());
}

TEST_F(SynthSequenceFiles, RefuseCountsSizesAndRatesOutOfRange) {
  const Sequence sequence = moving_rig_sequence();
  for (const std::int64_t frames : {std::int64_t{0}, std::int64_t{-1}, kMaxSequenceFrames + 1}) {
    const Status status = write_sequence(sequence, small(frames));
    EXPECT_EQ(status.code(), ErrorCode::kInvalidArgument) << frames;
    EXPECT_NE(status.message().find("100000"), std::string::npos) << status.message();
  }
  SequenceFiles wide = small(1);
  wide.width = 16385;
  EXPECT_EQ(write_sequence(sequence, wide).code(), ErrorCode::kInvalidArgument);
  for (const double fps : {0.0, -25.0, std::nan(""), 1e7}) {
    SequenceFiles files = small(1);
    files.fps = fps;
    EXPECT_EQ(write_sequence(sequence, files).code(), ErrorCode::kInvalidArgument) << fps;
  }
  EXPECT_FALSE(fs::exists(dir_)) << "nothing is written for bad parameters";
}

TEST(SynthSequenceTimestamps, AreTheFramesTimesInNanoseconds) {
  EXPECT_EQ(timestamp_ns(0, 25), 0);
  EXPECT_EQ(timestamp_ns(1, 25), 40000000);
  EXPECT_EQ(timestamp_ns(3, 30), 100000000);
  EXPECT_EQ(timestamp_ns(1, 30000.0 / 1001), 33366667);
  EXPECT_EQ(timestamp_ns(99999, 25), 3999960000000);
}

}  // namespace
}  // namespace stereocast::synth
