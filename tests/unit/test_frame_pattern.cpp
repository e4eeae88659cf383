#include <gtest/gtest.h>

#include "stereocast/frame_pattern.h"

namespace stereocast {
namespace {

std::string path_of(const char* pattern, std::int64_t n) {
  const Result<FramePattern> p = FramePattern::parse(pattern);
  EXPECT_TRUE(p.ok()) << pattern << ": " << p.status().to_string();
  return p.ok() ? p->path(n) : "";
}

TEST(FramePattern, FormatsTheOneNumberFieldItself) {
  EXPECT_EQ(path_of("seq/left_%04d.png", 7), "seq/left_0007.png");
  EXPECT_EQ(path_of("seq/left_%04d.png", 123456), "seq/left_123456.png");
  EXPECT_EQ(path_of("f%d.png", 42), "f42.png");
  EXPECT_EQ(path_of("%09d", 1), "000000001");
  EXPECT_TRUE(FramePattern::parse("a_%d.png")->numbered());
}

TEST(FramePattern, DoublePercentIsALiteralPercent) {
  EXPECT_EQ(path_of("50%%_grey.png", 3), "50%_grey.png");
  EXPECT_FALSE(FramePattern::parse("50%%_grey.png")->numbered());
  EXPECT_EQ(path_of("%%%03d%%.png", 5), "%005%.png");
}

TEST(FramePattern, EveryOtherPercentIsAnErrorNamingWhere) {
  // %s and %n would read or write memory if the pattern reached printf.
  for (const char* bad : {"seq/left_%s%s.png", "left_%n.png", "left_%999999999d.png",
                          "left_%4d.png", "left_%00d.png", "a%", "%d_%d.png", "%x", ""}) {
    const Result<FramePattern> p = FramePattern::parse(bad);
    ASSERT_FALSE(p.ok()) << bad;
    EXPECT_EQ(p.status().code(), ErrorCode::kInvalidArgument);
  }
  const Status s = FramePattern::parse("left_%s.png").status();
  EXPECT_NE(s.message().find("left_%s.png"), std::string::npos);
  EXPECT_NE(s.message().find("character 6"), std::string::npos) << s.message();
}

TEST(FramePattern, LongNamesStayNames) {
  const std::string name(300, 'a');
  EXPECT_EQ(path_of((name + "_%02d").c_str(), 3), name + "_03");
}

}  // namespace
}  // namespace stereocast
