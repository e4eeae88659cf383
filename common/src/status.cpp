#include "stereocast/status.h"

namespace stereocast {

std::string_view error_code_name(ErrorCode code) {
  switch (code) {
    case ErrorCode::kOk:
      return "ok";
    case ErrorCode::kInvalidArgument:
      return "invalid_argument";
    case ErrorCode::kSingularCamera:
      return "singular_camera";
    case ErrorCode::kSizeMismatch:
      return "size_mismatch";
    case ErrorCode::kEyeBehindScreen:
      return "eye_behind_screen";
    case ErrorCode::kIoError:
      return "io_error";
    case ErrorCode::kUnsupportedFormat:
      return "unsupported_format";
    case ErrorCode::kParseError:
      return "parse_error";
    case ErrorCode::kCorruptStream:
      return "corrupt_stream";
    case ErrorCode::kUnsupportedVersion:
      return "unsupported_version";
    case ErrorCode::kLimitExceeded:
      return "limit_exceeded";
    case ErrorCode::kTooFewMatches:
      return "too_few_matches";
    case ErrorCode::kUnsupportedInput:
      return "unsupported_input";
  }
  return "unknown";
}

std::string Status::to_string() const {
  if (ok()) return "ok";
  return std::string(error_code_name(code_)) + ": " + message_;
}

}  // namespace stereocast
