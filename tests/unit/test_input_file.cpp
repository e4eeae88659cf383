#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "stereocast/input_file.h"

namespace stereocast {
namespace {

namespace fs = std::filesystem;

fs::path scratch_dir() {
  const fs::path dir = fs::temp_directory_path() / "stereocast_test_input_file";
  fs::create_directories(dir);
  return dir;
}

TEST(InputFile, RefusesMissingFilesDirectoriesAndDevicesByName) {
  const fs::path dir = scratch_dir();
  const Status missing = check_regular_file((dir / "nope.json").string(), "rig file");
  EXPECT_EQ(missing.code(), ErrorCode::kIoError);
  EXPECT_NE(missing.message().find("no such file"), std::string::npos) << missing.message();
  const Status directory = check_regular_file(dir.string(), "rig file");
  EXPECT_EQ(directory.code(), ErrorCode::kIoError);
  EXPECT_NE(directory.message().find("is a directory"), std::string::npos);
  // /dev/zero is endless: it must be refused before a byte is read.
  const Result<std::string> zero = read_text_file("/dev/zero", "track file", 1 << 20);
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(zero.status().message().find("not a regular file"), std::string::npos);
}

TEST(InputFile, ReadsATextFileWholeAndRefusesOneOverTheLimit) {
  const fs::path path = scratch_dir() / "small.txt";
  std::ofstream(path) << "0123456789";
  const Result<std::string> text = read_text_file(path.string(), "track file", 10);
  ASSERT_TRUE(text.ok()) << text.status().to_string();
  EXPECT_EQ(*text, "0123456789");
  const Result<std::string> big = read_text_file(path.string(), "track file", 9);
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.status().code(), ErrorCode::kLimitExceeded);
}

}  // namespace
}  // namespace stereocast
