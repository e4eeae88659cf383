#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "stereocast/image_io.h"

namespace stereocast {
namespace {

namespace fs = std::filesystem;

class ImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("stereocast_io_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

Image gradient(int w, int h) {
  Image img(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        img.at(x, y, c) = static_cast<std::uint8_t>((x * 7 + y * 3 + c * 50) % 256);
  return img;
}

TEST_F(ImageIo, LosslessFormatsRoundTripExactly) {
  const Image img = gradient(37, 21);
  for (const char* ext : {".png", ".tif", ".exr", ".ppm"}) {
    const std::string p = path(std::string("img") + ext);
    ASSERT_TRUE(write_image(p, img).ok()) << ext;
    const Result<Image> back = read_image(p);
    ASSERT_TRUE(back.ok()) << ext << ": " << back.status().to_string();
    EXPECT_EQ(*back, img) << ext;
  }
}

TEST_F(ImageIo, JpegRoundTripsApproximately) {
  const Image img = gradient(64, 64);
  ASSERT_TRUE(write_image(path("img.jpg"), img).ok());
  const Result<Image> back = read_image(path("img.jpg"));
  ASSERT_TRUE(back.ok());
  ASSERT_TRUE(back->same_size(img));
  double err = 0;
  for (std::size_t i = 0; i < img.size(); ++i) err += std::abs(back->data()[i] - img.data()[i]);
  EXPECT_LT(err / static_cast<double>(img.size()), 20.0);
}

TEST_F(ImageIo, DeltaMapsAreFloatExrWithADeltaChannelAndKeepNaN) {
  DeltaMap d(13, 7);
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 13; ++x) d.at(x, y) = 0.001f * static_cast<float>(x * 31 + y) + 1e-7f;
  d.at(3, 3) = kUnknownDelta;
  ASSERT_TRUE(write_delta(path("d.exr"), d).ok());
  auto in = OIIO::ImageInput::open(path("d.exr"));
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().nchannels, 1);
  EXPECT_EQ(in->spec().channel_name(0), "delta");
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::FLOAT);
  in->close();
  const Result<DeltaMap> back = read_delta(path("d.exr"));
  ASSERT_TRUE(back.ok());
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 13; ++x) {
      if (x == 3 && y == 3)
        EXPECT_TRUE(std::isnan(back->at(x, y)));
      else
        EXPECT_EQ(back->at(x, y), d.at(x, y));  // bit-exact
    }
}

TEST_F(ImageIo, DeltaReaderTakesTheFirstChannelOfAnySingleChannelFloatImage) {
  // A PFM (or an EXR whose channel is called "Z") written by another program.
  Plane<float> z(5, 4, 1, 0.5f);
  z.at(1, 2) = 2.0f;
  auto out = OIIO::ImageOutput::create(path("z.exr"));
  OIIO::ImageSpec spec(5, 4, 1, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"Z"};
  ASSERT_TRUE(out->open(path("z.exr"), spec) && out->write_image(OIIO::TypeDesc::FLOAT, z.data()));
  out->close();
  const Result<DeltaMap> back = read_delta(path("z.exr"));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->at(1, 2), 2.0f);
  EXPECT_EQ(back->at(0, 0), 0.5f);
  // A PFM as other tools write it: "Pf", size, negative scale = little-endian, rows bottom-up.
  {
    std::FILE* f = std::fopen(path("d.pfm").c_str(), "wb");
    std::fprintf(f, "Pf\n5 4\n-1.0\n");
    for (int y = 3; y >= 0; --y) std::fwrite(z.row(y), sizeof(float), 5, f);
    std::fclose(f);
  }
  const Result<DeltaMap> pfm = read_delta(path("d.pfm"));
  ASSERT_TRUE(pfm.ok()) << pfm.status().to_string();
  EXPECT_EQ(pfm->at(1, 2), 2.0f);
  EXPECT_EQ(pfm->at(0, 0), 0.5f);
}

TEST_F(ImageIo, ScalarMapsKeepRawIntegerValues) {
  Plane<std::uint16_t> disp(6, 3, 1, 1000);
  disp.at(2, 1) = 65535;
  auto out = OIIO::ImageOutput::create(path("disp.png"));
  OIIO::ImageSpec spec(6, 3, 1, OIIO::TypeDesc::UINT16);
  ASSERT_TRUE(out->open(path("disp.png"), spec) &&
              out->write_image(OIIO::TypeDesc::UINT16, disp.data()));
  out->close();
  const Result<Plane<float>> back = read_scalar_map(path("disp.png"));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->at(0, 0), 1000.0f);
  EXPECT_EQ(back->at(2, 1), 65535.0f);
}

TEST_F(ImageIo, ErrorsNameTheFileAndTheProblem) {
  const Result<Image> missing = read_image(path("nope.png"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), ErrorCode::kIoError);
  EXPECT_NE(missing.status().message().find("nope.png"), std::string::npos);

  ASSERT_TRUE(write_image(path("colour.png"), gradient(4, 4)).ok());
  const Result<DeltaMap> not_float = read_delta(path("colour.png"));
  EXPECT_EQ(not_float.status().code(), ErrorCode::kUnsupportedFormat);

  {
    std::FILE* f = std::fopen(path("broken.png").c_str(), "wb");
    std::fputs("\x89PNG garbage", f);
    std::fclose(f);
  }
  EXPECT_FALSE(read_image(path("broken.png")).ok());
  EXPECT_FALSE(write_image(path("no_such_dir/x.png"), gradient(2, 2)).ok());
}

// A PNG of `w` x `h` RGB whose header is valid but whose pixel data is empty.
std::string png_header_only(std::uint32_t w, std::uint32_t h);

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST_F(ImageIo, AHeaderBeyondTheLimitsIsRefusedBeforeDecoding) {
  // A 70-byte PNG may declare 20000x20000: refused from its header, not allocated.
  write_bytes(path("huge.png"), png_header_only(20000, 20000));
  const Result<Image> huge = read_image(path("huge.png"));
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.status().code(), ErrorCode::kLimitExceeded);
  EXPECT_NE(huge.status().message().find("20000x20000"), std::string::npos);
  // Within both sides but beyond the per-unit sample budget.
  write_bytes(path("wide.png"), png_header_only(16384, 16384));
  EXPECT_EQ(probe_image(path("wide.png")).status().code(), ErrorCode::kLimitExceeded);
}

TEST_F(ImageIo, DirectoriesAndDevicesAreRefusedByName) {
  const Result<Image> dir = read_image(dir_.string());
  ASSERT_FALSE(dir.ok());
  EXPECT_NE(dir.status().message().find("is a directory"), std::string::npos);
  const Result<Image> zero = read_image("/dev/zero");
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(zero.status().message().find("not a regular file"), std::string::npos);
}

TEST_F(ImageIo, TruncatedFilesAreErrorsNotGreyRows) {
  ASSERT_TRUE(write_image(path("whole.jpg"), gradient(64, 48)).ok());
  const std::string jpeg = read_bytes(path("whole.jpg"));
  ASSERT_TRUE(read_image(path("whole.jpg")).ok());
  write_bytes(path("cut.jpg"), jpeg.substr(0, jpeg.size() * 2 / 3));
  const Result<Image> cut = read_image(path("cut.jpg"));
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.status().message().find("truncated"), std::string::npos) << cut.status().message();
  write_bytes(path("headers.jpg"), jpeg.substr(0, 40));
  EXPECT_FALSE(read_image(path("headers.jpg")).ok());

  ASSERT_TRUE(write_image(path("whole.png"), gradient(64, 48)).ok());
  const std::string png = read_bytes(path("whole.png"));
  write_bytes(path("cut.png"), png.substr(0, png.size() / 2));
  EXPECT_FALSE(read_image(path("cut.png")).ok());
}

TEST_F(ImageIo, AlphaIsDroppedWithoutDarkeningTheColour) {
  Image rgba(4, 2, 4, 0);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) {
      rgba.at(x, y, 0) = 200;
      rgba.at(x, y, 1) = 100;
      rgba.at(x, y, 2) = 50;
      rgba.at(x, y, 3) = static_cast<std::uint8_t>(x * 80);  // 0 = fully transparent
    }
  ASSERT_TRUE(write_image(path("alpha.png"), rgba).ok());
  const Result<ImageFileInfo> info = probe_image(path("alpha.png"));
  ASSERT_TRUE(info.ok());
  EXPECT_TRUE(info->has_alpha);
  const Result<Image> back = read_image(path("alpha.png"));
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_EQ(back->at(0, 0, 0), 200);  // alpha 0: the colour, not black
  EXPECT_EQ(back->at(0, 1, 1), 100);
  EXPECT_EQ(back->at(3, 1, 2), 50);
}

TEST_F(ImageIo, AWriteToAFullDiskIsAnError) {
  // OpenImageIO's PNG writer reported success on a full disk.
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  for (const char* name : {"full.png", "full.exr", "full.jpg", "full.tif"}) {
    fs::create_symlink("/dev/full", path(name));
    const Status s = std::string(name).ends_with(".exr")
                         ? write_delta(path(name), DeltaMap(64, 64, 1, 0.5f))
                         : write_image(path(name), gradient(64, 64));
    EXPECT_EQ(s.code(), ErrorCode::kIoError) << name;
  }
}

std::string png_header_only(std::uint32_t w, std::uint32_t h) {
  const auto be32 = [](std::uint32_t v) {
    return std::string{char(v >> 24), char(v >> 16 & 0xFF), char(v >> 8 & 0xFF), char(v & 0xFF)};
  };
  const auto chunk = [&](const std::string& type, const std::string& data) {
    const std::string body = type + data;
    const auto crc = static_cast<std::uint32_t>(
        crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
    return be32(static_cast<std::uint32_t>(data.size())) + body + be32(crc);
  };
  const std::string ihdr = be32(w) + be32(h) + std::string{8, 2, 0, 0, 0};
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) +
         chunk("IDAT", std::string("\x78\x9c\x03\x00\x00\x00\x00\x01", 8)) + chunk("IEND", "");
}

}  // namespace
}  // namespace stereocast
