#include "tool_steps.h"

#include <filesystem>
#include <system_error>

namespace stereocast::synth_tool {

Status make_output_directory(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error)
    return Status(ErrorCode::kIoError, "cannot create directory '" + dir + "': " + error.message());
  return Status::Ok();
}

// "640x480" -> (640, 480).
Status parse_size(const std::string& text, int& width, int& height) {
  const Status bad(ErrorCode::kInvalidArgument, "--size must be WIDTHxHEIGHT with sides in 1.." +
                                                    std::to_string(kMaxImageSide) + ", got '" +
                                                    text + "'");
  const std::size_t x = text.find('x');
  if (x == std::string::npos) return bad;
  try {
    std::size_t used_w = 0, used_h = 0;
    width = std::stoi(text.substr(0, x), &used_w);
    height = std::stoi(text.substr(x + 1), &used_h);
    if (used_w != x || used_h != text.size() - x - 1) return bad;
  } catch (const std::exception&) {
    return bad;
  }
  if (width <= 0 || height <= 0 || width > kMaxImageSide || height > kMaxImageSide) return bad;
  return Status::Ok();
}

}  // namespace stereocast::synth_tool
