#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "stereocast/status.h"

namespace stereocast {
namespace {

Result<int> parse_positive(int v) {
  if (v <= 0) return Status(ErrorCode::kInvalidArgument, "need a positive value");
  return v;
}

Status twice(int v, int& out) {
  Result<int> r = parse_positive(v);
  STEREOCAST_RETURN_IF_ERROR(r.status());
  out = 2 * *r;
  return Status::Ok();
}

Result<std::pair<int, int>> doubled_pair(int v) {
  STEREOCAST_ASSIGN_OR_RETURN(const int a, parse_positive(v));
  int b = 0;
  STEREOCAST_ASSIGN_OR_RETURN(b, parse_positive(a + 1));
  return std::pair<int, int>{2 * a, 2 * b};
}

TEST(Status, AssignOrReturnDeclaresOrAssignsAndPropagatesTheError) {
  const Result<std::pair<int, int>> good = doubled_pair(3);
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(good->first, 6);
  EXPECT_EQ(good->second, 8);
  const Result<std::pair<int, int>> bad = doubled_pair(0);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(bad.status().message(), "need a positive value");
}

TEST(Status, CarriesStableNamesAndMessages) {
  const Status s(ErrorCode::kSizeMismatch, "colour is 4x4 but delta is 2x2");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.to_string(), "size_mismatch: colour is 4x4 but delta is 2x2");
  EXPECT_EQ(error_code_name(ErrorCode::kEyeBehindScreen), "eye_behind_screen");
  EXPECT_EQ(error_code_name(ErrorCode::kTooFewMatches), "too_few_matches");
  EXPECT_EQ(error_code_name(ErrorCode::kUnsupportedInput), "unsupported_input");
  EXPECT_TRUE(Status::Ok().ok());
}

TEST(Status, ResultAndReturnIfError) {
  int out = 0;
  EXPECT_TRUE(twice(3, out).ok());
  EXPECT_EQ(out, 6);
  const Status bad = twice(-1, out);
  EXPECT_EQ(bad.code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(out, 6);
}

}  // namespace
}  // namespace stereocast

#include "stereocast/image_metrics.h"

namespace stereocast {
namespace {

TEST(ImageMetrics, PsnrOfAKnownErrorAndUnderAMask) {
  Image a(4, 2, 3, 100), b(4, 2, 3, 100);
  EXPECT_EQ(psnr(a, b), 99.0);
  for (int c = 0; c < 3; ++c) b.at(1, 1, c) = 110;  // one pixel off by 10: MSE = 100 / 8
  EXPECT_NEAR(psnr(a, b), 10 * std::log10(255.0 * 255.0 * 8 / 100), 1e-9);
  Mask only_that(4, 2, 1, 0);
  only_that.at(1, 1) = 1;
  EXPECT_NEAR(psnr(a, b, only_that), 10 * std::log10(255.0 * 255.0 / 100), 1e-9);
  Mask elsewhere(4, 2, 1, 1);
  elsewhere.at(1, 1) = 0;
  EXPECT_EQ(psnr(a, b, elsewhere), 99.0);
}

}  // namespace
}  // namespace stereocast
