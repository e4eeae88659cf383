#include <gtest/gtest.h>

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

TEST(Status, CarriesStableNamesAndMessages) {
  const Status s(ErrorCode::kSizeMismatch, "colour is 4x4 but delta is 2x2");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.to_string(), "size_mismatch: colour is 4x4 but delta is 2x2");
  EXPECT_EQ(error_code_name(ErrorCode::kEyeBehindScreen), "eye_behind_screen");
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
