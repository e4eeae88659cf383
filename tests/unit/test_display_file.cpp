#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <tuple>

#include "stereocast/display_file.h"
#include "stereocast/head_track.h"
#include "stereocast/limits.h"

namespace stereocast {
namespace {

constexpr const char* kDesktop = R"({
  "screen": {"origin": [-0.265, 0.149, 0], "right": [1, 0, 0], "down": [0, -1, 0],
             "size_m": [0.531, 0.299], "resolution": [1920, 1080]},
  "viewer": {"ipd_m": 0.064, "receiver_to_eyes_m": [0, -0.08, 0.02], "nominal_distance_m": 0.65}
})";

TEST(DisplayFile, ReadsScreenAndViewer) {
  const Result<DisplaySetup> setup = parse_display(kDesktop, "desktop.json");
  ASSERT_TRUE(setup.ok()) << setup.status().to_string();
  const Display& d = setup->display;
  EXPECT_EQ(d.screen().width_px, 1920);
  EXPECT_DOUBLE_EQ(d.screen().height_m, 0.299);
  EXPECT_DOUBLE_EQ(d.viewer().ipd_m, 0.064);
  EXPECT_EQ(d.viewer().receiver_to_eyes_m, (Vec3{0, -0.08, 0.02}));
  EXPECT_EQ(d.viewer().eye_axis, (Vec3{1, 0, 0}));  // default
  EXPECT_EQ(d.normal(), (Vec3{0, 0, -1}));
  EXPECT_FALSE(setup->placement.has_value());
}

TEST(DisplayFile, ReadsAPlacementOverride) {
  std::string text = kDesktop;
  text.insert(
      text.rfind('}'),
      R"(, "placement": {"scale": 0.1, "R": [[1,0,0],[0,-1,0],[0,0,-1]], "t": [0, 0, 0.65]})");
  const Result<DisplaySetup> setup = parse_display(text, "d.json");
  ASSERT_TRUE(setup.ok()) << setup.status().to_string();
  ASSERT_TRUE(setup->placement.has_value());
  EXPECT_EQ(setup->placement->scale, 0.1);
}

TEST(DisplayFile, ErrorsNameTheFileAndTheField) {
  const Status missing = parse_display(R"({"viewer": {}})", "d.json").status();
  EXPECT_EQ(missing.code(), ErrorCode::kParseError);
  const Status bad_size =
      parse_display(
          R"({"screen": {"origin": [0,0,0], "right": [1,0,0], "down": [0,1,0], "size_m": [0.5], "resolution": [10, 10]}})",
          "d.json")
          .status();
  EXPECT_NE(bad_size.message().find("screen.size_m"), std::string::npos) << bad_size.message();
  const Status skewed =
      parse_display(
          R"({"screen": {"origin": [0,0,0], "right": [1,0,0], "down": [0.5,0.8660254,0], "size_m": [0.5, 0.3], "resolution": [10, 10]}})",
          "d.json")
          .status();
  EXPECT_EQ(skewed.code(), ErrorCode::kInvalidArgument);
  EXPECT_NE(skewed.message().find("d.json"), std::string::npos);
  std::string text = kDesktop;
  text.insert(text.rfind('}'),
              R"(, "placement": {"scale": -1, "R": [[1,0,0],[0,1,0],[0,0,1]], "t": [0, 0, 0]})");
  EXPECT_EQ(parse_display(text, "d.json").status().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(read_display_file("/nonexistent.json").status().code(), ErrorCode::kIoError);
}

TEST(HeadTrack, ReadsMatrixRows) {
  const Result<HeadTrack> track = parse_head_track(
      "# t, 4x4 receiver->tracker\n"
      "0.0, 1,0,0,0.1, 0,1,0,0.2, 0,0,1,0.6, 0,0,0,1\n"
      "0.5  1 0 0 0.2  0 1 0 0.2  0 0 1 0.6  0 0 0 1\n",
      "m.csv");
  ASSERT_TRUE(track.ok()) << track.status().to_string();
  EXPECT_EQ(track->format, TrackFormat::kMatrix);
  ASSERT_EQ(track->samples.size(), 2u);
  EXPECT_EQ(track->samples[1].t, 0.5);
  EXPECT_EQ(track->samples[1].pose.p, (Vec3{0.2, 0.2, 0.6}));
}

TEST(HeadTrack, ReadsQuaternionRowsWithAHeader) {
  const double s = std::sqrt(0.5);
  const Result<HeadTrack> track =
      parse_head_track("t,px,py,pz,qw,qx,qy,qz\n0,0,0,0.6,1,0,0,0\n0.1,0,0,0.6," +
                           std::to_string(s) + ",0," + std::to_string(s) + ",0\n",
                       "q.csv");
  ASSERT_TRUE(track.ok()) << track.status().to_string();
  EXPECT_EQ(track->format, TrackFormat::kQuaternion);
  // 90 degrees about y: x goes to −z.
  const Vec3 x = track->samples[1].pose.R * Vec3{1, 0, 0};
  EXPECT_NEAR(x.z, -1, 1e-6);
}

TEST(HeadTrack, ReadsMpegPoseTracesInTrackerAxes) {
  TrackReadOptions options;
  options.trace_origin = {0, 0, 0.6};
  options.frame_rate = 25;
  const Result<HeadTrack> track = parse_head_track(
      "X,Y,Z,Yaw,Pitch,Roll\n0,0,0,0,0,0\n0.1,0.2,0.05,90,0,0\n", "trace.csv", options);
  ASSERT_TRUE(track.ok()) << track.status().to_string();
  EXPECT_EQ(track->format, TrackFormat::kPoseTrace);
  EXPECT_EQ(track->samples[1].t, 1.0 / 25);
  // 0.1 forward (toward the screen, −z), 0.2 left (−x), 0.05 up (+y).
  const Vec3 p = track->samples[1].pose.p;
  EXPECT_NEAR(p.x, -0.2, 1e-12);
  EXPECT_NEAR(p.y, 0.05, 1e-12);
  EXPECT_NEAR(p.z, 0.5, 1e-12);
  // Yaw 90: turned left (now facing −x), so the right eye axis (+x) points at the screen (−z).
  const Vec3 right = track->samples[1].pose.R * Vec3{1, 0, 0};
  EXPECT_NEAR(right.z, -1, 1e-12);
}

TEST(HeadTrack, MalformedLinesAreErrorsNamingTheLine) {
  const Status bad = parse_head_track("0,0,0,0.6,1,0,0,0\n0.1,0,0,x,1,0,0,0\n", "q.csv").status();
  EXPECT_EQ(bad.code(), ErrorCode::kParseError);
  EXPECT_NE(bad.message().find("q.csv:2"), std::string::npos) << bad.message();
  const Status columns = parse_head_track("0,0,0,0.6,1,0,0,0\n0.1,0,0\n", "q.csv").status();
  EXPECT_NE(columns.message().find("q.csv:2"), std::string::npos);
  const Status backwards =
      parse_head_track("1,0,0,0.6,1,0,0,0\n0.5,0,0,0.6,1,0,0,0\n", "q.csv").status();
  EXPECT_NE(backwards.message().find("backwards"), std::string::npos);
  const Status nan_pose = parse_head_track("0,nan,0,0.6,1,0,0,0\n", "q.csv").status();
  EXPECT_EQ(nan_pose.code(), ErrorCode::kParseError);
  const Status zero_q = parse_head_track("0,0,0,0.6,0,0,0,0\n", "q.csv").status();
  EXPECT_NE(zero_q.message().find("q.csv:1"), std::string::npos);
  EXPECT_EQ(parse_head_track("# nothing\n", "e.csv").status().code(), ErrorCode::kParseError);
  EXPECT_EQ(read_head_track("/nonexistent.csv").status().code(), ErrorCode::kIoError);
}

// `read` on a file holding `text`, then on a directory, /dev/zero and a missing path: the
// file reads, the others are kIoError with a message that starts with the path.
void expect_reads_only_regular_files(const std::string& name, const std::string& text,
                                     const std::function<Status(const std::string&)>& read) {
  const std::filesystem::path dir =
      std::filesystem::path(testing::TempDir()) / "stereocast_text_inputs";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  const Status good = read(path);
  EXPECT_TRUE(good.ok()) << good.to_string();
  for (const auto& [bad, says] : {std::pair{dir.string(), "directory"},
                                  {std::string("/dev/zero"), "not a regular file"},
                                  {path + ".missing", "no such file"}}) {
    const Status status = read(bad);
    EXPECT_EQ(status.code(), ErrorCode::kIoError) << status.to_string();
    EXPECT_EQ(status.message().rfind(bad + ": ", 0), 0u) << status.message();
    EXPECT_NE(status.message().find(says), std::string::npos) << status.message();
  }
}

TEST(DisplayFile, ReadsAFileAndRefusesDirectoriesDevicesAndMissingPathsByName) {
  expect_reads_only_regular_files("desktop.json", kDesktop, [](const std::string& path) {
    return read_display_file(path).status();
  });
}

// kDesktop with its resolution replaced.
std::string with_resolution(const std::string& resolution) {
  std::string text = kDesktop;
  const std::string old = "[1920, 1080]";
  return text.replace(text.find(old), old.size(), resolution);
}

TEST(DisplayFile, AResolutionBeyondTheDecodersLimitIsRefusedBeforeAnythingExists) {
  EXPECT_TRUE(parse_display(with_resolution("[16384, 16384]"), "d.json").ok());
  for (const char* resolution : {"[65536, 65536]", "[16385, 1080]", "[1920, 1e300]"}) {
    const Status status = parse_display(with_resolution(resolution), "d.json").status();
    EXPECT_EQ(status.code(), ErrorCode::kLimitExceeded) << resolution;
    EXPECT_NE(status.message().find("screen.resolution"), std::string::npos) << status.message();
    EXPECT_NE(status.message().find("16384"), std::string::npos) << status.message();
  }
  EXPECT_EQ(parse_display(with_resolution("[1920.5, 1080]"), "d.json").status().code(),
            ErrorCode::kParseError);
  // The same limit holds for a display built in code.
  Screen screen;
  screen.width_px = screen.height_px = 65536;
  EXPECT_EQ(Display::create(screen, Viewer{}).status().code(), ErrorCode::kLimitExceeded);
}

TEST(DisplayFile, ANumberBeyondADoubleIsRefusedWithItsLine) {
  std::string text = kDesktop;
  text.replace(text.find("0.299"), 5, "1e999");
  const Status status = parse_display(text, "d.json").status();
  EXPECT_EQ(status.code(), ErrorCode::kParseError);
  EXPECT_NE(status.message().find("d.json: line 3, column"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("\"screen.size_m[1]\" is 1e999"), std::string::npos)
      << status.message();
  // A document that is nothing but the number has no field to name.
  EXPECT_NE(parse_display("-1e999", "d.json").status().message().find("the value is -1e999"),
            std::string::npos);
}

TEST(DisplayFile, AbsurdLengthsAndCoordinatesAreRefusedAsSuch) {
  for (const auto& [from, to, field] :
       {std::tuple{"[-0.265, 0.149, 0]", "[-0.265, 0.149, 1e300]", "screen origin"},
        {"[0.531, 0.299]", "[0.531, 2e6]", "height_m"},
        {"[0, -0.08, 0.02]", "[0, -1e7, 0.02]", "receiver_to_eyes_m"},
        {"0.65}", "1e300}", "nominal_distance_m"}}) {
    std::string text = kDesktop;
    text.replace(text.find(from), std::string(from).size(), to);
    const Status status = parse_display(text, "d.json").status();
    EXPECT_EQ(status.code(), ErrorCode::kInvalidArgument) << to;
    EXPECT_NE(status.message().find(field), std::string::npos) << status.message();
    EXPECT_NE(status.message().find("1000000 m"), std::string::npos) << status.message();
  }
}

TEST(HeadTrack, ReadsAFileAndRefusesDirectoriesDevicesAndMissingPathsByName) {
  expect_reads_only_regular_files("track.csv", "0,0,0,0.6,1,0,0,0\n", [](const std::string& path) {
    return read_head_track(path).status();
  });
}

TEST(HeadTrack, NonFiniteFieldsAreRefusedNamingTheColumnAndTheLine) {
  struct Case {
    const char* text;
    const char* says;
  };
  for (const Case& c : {
           Case{"0,0,0,0.6,1,0,0,0\n0.1,0,0,0.6,1,0,nan,0\n", "q.csv:2: column 7 (qy) is 'nan'"},
           Case{"0,0,0,0.6,1,0,0,0\ninf,0,0,0.6,1,0,0,0\n", "q.csv:2: column 1 (t) is 'inf'"},
           Case{"# m\n0 1 0 0 0 0 1 0 0 0 0 1 -infinity 0 0 0 1\n", "q.csv:2: column 13 (m23)"},
           Case{"X,Y,Z,Yaw,Pitch,Roll\n0,0,0,0,0,0\n0,0,0,NaN,0,0\n", "q.csv:3: column 4 (Yaw)"},
           Case{"0,0,0,0.6,1,0,0,0\n0.1,1e999,0,0.6,1,0,0,0\n", "q.csv:2: '1e999' is beyond"},
       }) {
    const Status status = parse_head_track(c.text, "q.csv").status();
    EXPECT_EQ(status.code(), ErrorCode::kParseError) << c.text;
    EXPECT_NE(status.message().find(c.says), std::string::npos) << status.message();
  }
}

TEST(HeadTrack, AbsurdPositionsAreRefusedAsSuch) {
  for (const char* text : {"0,0,0,1e300,1,0,0,0\n", "0 1 0 0 2e6 0 1 0 0 0 0 1 0 0 0 0 1\n",
                           "X,Y,Z,Yaw,Pitch,Roll\n-1e300,0,0,0,0,0\n"}) {
    const Status status = parse_head_track(text, "far.csv").status();
    EXPECT_EQ(status.code(), ErrorCode::kParseError) << text;
    EXPECT_NE(status.message().find("far.csv:"), std::string::npos) << status.message();
    EXPECT_NE(status.message().find("pose position"), std::string::npos) << status.message();
    EXPECT_NE(status.message().find("1000000 m"), std::string::npos) << status.message();
  }
}

}  // namespace
}  // namespace stereocast

namespace stereocast {
namespace {

TEST(SampleFiles, DisplaysAndTracksParseAndKeepEyesInFrontOfTheScreen) {
  const std::string samples = std::string(STEREOCAST_SOURCE_DIR) + "/samples/";
  for (const char* display_file : {"displays/desktop.json", "displays/tv.json"}) {
    const Result<DisplaySetup> setup = read_display_file(samples + display_file);
    ASSERT_TRUE(setup.ok()) << setup.status().to_string();
    const Display& d = setup->display;
    EXPECT_LT(norm(d.centre()), 1e-4)
        << display_file << ": the screen is centred on the tracker origin";
    TrackReadOptions options;
    options.trace_origin = d.nominal_eye();
    for (const char* track_file : {"tracks/sway.csv", "tracks/lean.csv", "tracks/walk_past.csv"}) {
      const Result<HeadTrack> track = read_head_track(samples + track_file, options);
      ASSERT_TRUE(track.ok()) << track.status().to_string();
      EXPECT_EQ(track->samples.size(), 120u);
      for (const TrackSample& s : track->samples) {
        const EyePair eyes = eyes_for_pose(d, s.pose);
        EXPECT_TRUE(d.eye_view(eyes.left).ok() && d.eye_view(eyes.right).ok()) << track_file;
      }
    }
  }
}

}  // namespace
}  // namespace stereocast
