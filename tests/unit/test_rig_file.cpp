#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "stereocast/limits.h"
#include "stereocast/rig_file.h"

namespace stereocast {
namespace {

constexpr const char* kRig = R"({"cameras": [
  {"name": "left", "width": 450, "height": 375,
   "K": [[450, 0, 224.5], [0, 450, 187], [0, 0, 1]], "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
   "C": [0, 0, 0]},
  {"name": "right_2", "width": 450, "height": 375,
   "C": [1, 0, 0], "U": [0.002, 0, 0], "V": [0, 0.002, 0], "O": [-0.45, -0.375, 1]}]})";

TEST(RigFile, ReadsBothCameraFormsAndRoundTrips) {
  const Result<std::vector<RigCamera>> rig = parse_rig(kRig, "rig.json");
  ASSERT_TRUE(rig.ok()) << rig.status().to_string();
  ASSERT_EQ(rig->size(), 2u);
  EXPECT_EQ((*rig)[0].name, "left");
  EXPECT_DOUBLE_EQ((*rig)[0].view.U().x, 1.0 / 450);  // P = Rᵀ·K⁻¹
  EXPECT_TRUE((*rig)[0].K.has_value());
  EXPECT_EQ((*rig)[1].view.C(), (Vec3{1, 0, 0}));
  EXPECT_FALSE((*rig)[1].K.has_value());
  const Result<std::vector<RigCamera>> again = parse_rig(rig_to_json(*rig), "again");
  ASSERT_TRUE(again.ok());
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ((*again)[i].view.P(), (*rig)[i].view.P());
    EXPECT_EQ((*again)[i].view.C(), (*rig)[i].view.C());
  }
}

Status parse_error(const std::string& text) { return parse_rig(text, "bad.json").status(); }

TEST(RigFile, ErrorsNameTheFileTheCameraAndTheProblem) {
  const Status not_json = parse_error("{\"cameras\": [");
  EXPECT_EQ(not_json.code(), ErrorCode::kParseError);
  EXPECT_NE(not_json.message().find("bad.json"), std::string::npos);

  EXPECT_EQ(parse_error(R"({"cameras": []})").code(), ErrorCode::kParseError);
  const Status bad_name = parse_error(
      R"({"cameras": [{"name": "a b", "width": 4, "height": 4, "C": [0,0,0], "U": [1,0,0], "V": [0,1,0], "O": [0,0,1]}]})");
  EXPECT_NE(bad_name.message().find("cameras[0]"), std::string::npos);
  const std::string cam =
      R"({"name": "a", "width": 4, "height": 4, "C": [0,0,0], "U": [1,0,0], "V": [0,1,0], "O": [0,0,1]})";
  EXPECT_NE(parse_error("{\"cameras\": [" + cam + "," + cam + "]}").message().find("duplicate"),
            std::string::npos);
  const Status singular = parse_error(
      R"({"cameras": [{"name": "s", "width": 4, "height": 4, "C": [0,0,0], "U": [1,0,0], "V": [2,0,0], "O": [0,0,1]}]})");
  EXPECT_EQ(singular.code(), ErrorCode::kSingularCamera);
  EXPECT_NE(singular.message().find("\"s\""), std::string::npos);
  // Distortion acts on K⁻¹'s coordinates: the U, V, O form cannot carry it.
  const Status distorted = parse_error(
      R"({"cameras": [{"name": "d", "width": 4, "height": 4, "C": [0,0,0], "U": [1,0,0], "V": [0,1,0], "O": [0,0,1], "distortion": [0.1, 0, 0, 0]}]})");
  EXPECT_EQ(distorted.code(), ErrorCode::kParseError);
  EXPECT_NE(distorted.message().find("\"K\", \"R\", \"C\" form"), std::string::npos)
      << distorted.message();
  EXPECT_TRUE(
      parse_rig(
          R"({"cameras": [{"name": "z", "width": 4, "height": 4, "C": [0,0,0], "U": [1,0,0], "V": [0,1,0], "O": [0,0,1], "distortion": [0, 0, 0, 0]}]})",
          "ok")
          .ok());
  EXPECT_EQ(
      parse_error(
          R"({"cameras": [{"name": "w", "width": 0, "height": 4, "C": [0,0,0], "U": [1,0,0], "V": [0,1,0], "O": [0,0,1]}]})")
          .code(),
      ErrorCode::kParseError);
  EXPECT_EQ(read_rig_file("/nonexistent/rig.json").status().code(), ErrorCode::kIoError);
}

// A camera entry with the given extra keys, in the U, V, O form unless they say otherwise.
std::string camera(const std::string& keys) {
  return R"({"cameras": [{"name": "c", )" + keys + "}]}";
}

TEST(RigFile, ReadsAFileAndRefusesDirectoriesDevicesAndMissingPathsByName) {
  const std::filesystem::path dir =
      std::filesystem::path(testing::TempDir()) / "stereocast_rig_file_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "rig.json").string();
  std::ofstream(path) << kRig;
  const Result<std::vector<RigCamera>> rig = read_rig_file(path);
  ASSERT_TRUE(rig.ok()) << rig.status().to_string();
  EXPECT_EQ(rig->size(), 2u);
  for (const std::string& bad : {dir.string(), std::string("/dev/zero"), path + ".missing"}) {
    const Status status = read_rig_file(bad).status();
    EXPECT_EQ(status.code(), ErrorCode::kIoError) << bad;
    EXPECT_EQ(status.message().rfind(bad + ": ", 0), 0u) << status.message();
  }
  EXPECT_NE(read_rig_file("/dev/zero").status().message().find("not a regular file"),
            std::string::npos);
  EXPECT_NE(read_rig_file(dir.string()).status().message().find("directory"), std::string::npos);
  EXPECT_NE(read_rig_file(path + ".missing").status().message().find("no such file"),
            std::string::npos);
}

TEST(RigFile, SidesAreHeldToTheDecodersLimit) {
  const auto sized = [](int width, int height) {
    return parse_rig(camera(R"("width": )" + std::to_string(width) + R"(, "height": )" +
                            std::to_string(height) +
                            R"(, "C": [0,0,0], "U": [1,0,0], "V": [0,1,0], "O": [0,0,1])"),
                     "big.json")
        .status();
  };
  EXPECT_TRUE(sized(limits::kMaxSide, limits::kMaxSide).ok());
  for (const auto& [width, height] : {std::pair{limits::kMaxSide + 1, 4}, {4, 32768}}) {
    const Status status = sized(width, height);
    EXPECT_EQ(status.code(), ErrorCode::kLimitExceeded) << status.to_string();
    EXPECT_NE(status.message().find("1..16384"), std::string::npos) << status.message();
  }
}

TEST(RigFile, ACameraInBothFormsIsRefusedNamingBoth) {
  const Status both = parse_error(camera(
      R"("width": 4, "height": 4, "C": [0,0,0], "K": [[4,0,1.5],[0,4,1.5],[0,0,1]],
         "R": [[1,0,0],[0,1,0],[0,0,1]], "U": [1,0,0], "V": [0,1,0], "O": [0,0,1])"));
  EXPECT_EQ(both.code(), ErrorCode::kParseError);
  for (const char* key : {"\"K\"", "\"R\"", "\"U\"", "\"V\"", "\"O\"", "cameras[0]"})
    EXPECT_NE(both.message().find(key), std::string::npos) << both.message();
  // One key of the other form is enough to be ambiguous.
  EXPECT_EQ(parse_error(
                camera(R"("width": 4, "height": 4, "C": [0,0,0], "K": [[4,0,1.5],[0,4,1.5],[0,0,1]],
         "R": [[1,0,0],[0,1,0],[0,0,1]], "O": [0,0,1])"))
                .code(),
            ErrorCode::kParseError);
  const Status missing_v =
      parse_error(camera(R"("width": 4, "height": 4, "C": [0,0,0], "U": [1,0,0], "O": [0,0,1])"));
  EXPECT_NE(missing_v.message().find("\"V\""), std::string::npos) << missing_v.message();
}

TEST(RigFile, ANumberBeyondADoubleIsRefusedWithItsLine) {
  // JSON has no NaN or infinity; an overflowing literal is the one way to write one.
  const Status status = parse_error(
      "{\"cameras\": [{\"name\": \"c\", \"width\": 4, \"height\": 4,\n"
      "  \"C\": [0, 0, 0], \"U\": [1, 0, 0], \"V\": [0, 1, 0],\n"
      "  \"O\": [0, 1e999, 1]}]}");
  EXPECT_EQ(status.code(), ErrorCode::kParseError);
  EXPECT_NE(status.message().find("bad.json"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("line 3"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("\"cameras[0].O[1]\" is 1e999"), std::string::npos)
      << status.message();
}

}  // namespace
}  // namespace stereocast

namespace stereocast {
namespace {

// EuRoC's left camera (752x480, the published radial-tangential calibration).
std::string euroc_camera(const std::string& distortion) {
  return camera(R"("width": 752, "height": 480, "C": [0, 0, 0],
      "K": [[458.654, 0, 367.215], [0, 457.296, 248.375], [0, 0, 1]],
      "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "distortion": )" +
                distortion);
}

TEST(RigFile, ReadsAndWritesLensDistortion) {
  for (const char* coefficients : {"[-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]",
                                   "[-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0]"}) {
    const Result<std::vector<RigCamera>> rig = parse_rig(euroc_camera(coefficients), "euroc");
    ASSERT_TRUE(rig.ok()) << rig.status().to_string();
    const std::optional<LensDistortion>& lens = (*rig)[0].distortion;
    ASSERT_TRUE(lens.has_value());
    EXPECT_DOUBLE_EQ(lens->k1, -0.28340811);
    EXPECT_DOUBLE_EQ(lens->p2, 1.76187114e-05);
    const Result<std::vector<RigCamera>> again = parse_rig(rig_to_json(*rig), "again");
    ASSERT_TRUE(again.ok()) << again.status().to_string();
    ASSERT_TRUE((*again)[0].distortion.has_value());
    EXPECT_EQ((*again)[0].distortion->has_k3, lens->has_k3);
    EXPECT_DOUBLE_EQ((*again)[0].distortion->k2, lens->k2);
  }
  // Zeros are a pinhole camera, as v1 files wrote it.
  const Result<std::vector<RigCamera>> zero = parse_rig(euroc_camera("[0, 0, 0, 0]"), "zero");
  ASSERT_TRUE(zero.ok());
  EXPECT_FALSE((*zero)[0].distortion.has_value());
  EXPECT_EQ(rig_to_json(*zero).find("distortion"), std::string::npos);
}

TEST(RigFile, LensDistortionIsTheModelOpenCvUses) {
  const LensDistortion lens{-0.2, 0.05, 0.001, -0.002, 0.01, true};
  double xd, yd;
  lens.distort(0.3, -0.4, xd, yd);
  // r² = 0.25: radial = 1 - 0.05 + 0.003125 + 0.00015625.
  const double radial = 1 + 0.25 * (-0.2 + 0.25 * (0.05 + 0.25 * 0.01));
  EXPECT_NEAR(xd, 0.3 * radial + 2 * 0.001 * 0.3 * -0.4 + -0.002 * (0.25 + 2 * 0.09), 1e-15);
  EXPECT_NEAR(yd, -0.4 * radial + 0.001 * (0.25 + 2 * 0.16) + 2 * -0.002 * 0.3 * -0.4, 1e-15);
}

TEST(RigFile, ALensThatFoldsWithinTheImageIsRefused) {
  // k1 alone at EuRoC's strength peaks at radius 1/sqrt(3·0.283) ≈ 1.08, imaging 0.72: short
  // of the corners (about 1.0), so two ideal points would share a pixel there.
  const Status folds = parse_error(euroc_camera("[-0.2834, 0, 0, 0]"));
  EXPECT_EQ(folds.code(), ErrorCode::kInvalidArgument) << folds.to_string();
  for (const char* part : {"cameras[0]", "\"c\"", "folds", "-0.2834"})
    EXPECT_NE(folds.message().find(part), std::string::npos) << folds.message();
  // The same lens on a sensor a third the size never reaches its fold.
  EXPECT_TRUE(parse_rig(camera(R"("width": 250, "height": 160, "C": [0, 0, 0],
      "K": [[458.654, 0, 124.5], [0, 457.296, 79.5], [0, 0, 1]],
      "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "distortion": [-0.2834, 0, 0, 0])"),
                        "small")
                  .ok());
  // Tangential terms strong enough to turn the map over.
  EXPECT_EQ(parse_error(euroc_camera("[0, 0, 2, 0]")).code(), ErrorCode::kInvalidArgument);
  // Not a lens model at all.
  for (const char* bad : {"[0.1, 0.2]", "[0.1, 0, 0, 0, 0, 0]", "\"barrel\"", "[0, \"a\", 0, 0]"})
    EXPECT_EQ(parse_error(euroc_camera(bad)).code(), ErrorCode::kParseError) << bad;
  EXPECT_EQ(parse_error(euroc_camera("[1e999, 0, 0, 0]")).code(), ErrorCode::kParseError);
  // Coefficients that are not finite (JSON cannot spell them; the check is the library's).
  const Mat3 K = Mat3::from_rows({458.654, 0, 367.215}, {0, 457.296, 248.375}, {0, 0, 1});
  EXPECT_EQ(check_lens(LensDistortion{NAN, 0, 0, 0, 0, false}, K, 752, 480).code(),
            ErrorCode::kInvalidArgument);
  EXPECT_TRUE(
      check_lens(LensDistortion{-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0, false}, K,
                 752, 480)
          .ok());
}

}  // namespace
}  // namespace stereocast
