#include "stereocast/input_file.h"

#include <filesystem>
#include <fstream>
#include <system_error>

namespace stereocast {

Status check_regular_file(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (status.type() == fs::file_type::not_found)
    return Status(ErrorCode::kIoError, path + ": no such file (" + what + ")");
  if (error) return Status(ErrorCode::kIoError, path + ": " + error.message() + " (" + what + ")");
  if (status.type() == fs::file_type::directory)
    return Status(ErrorCode::kIoError, path + ": is a directory; the " + what + " must be a file");
  if (status.type() != fs::file_type::regular)
    return Status(
        ErrorCode::kIoError,
        path + ": not a regular file (a device, pipe or socket); the " + what + " must be a file");
  return Status::Ok();
}

Result<std::string> read_text_file(const std::string& path, const std::string& what,
                                   std::uint64_t max_bytes) {
  STEREOCAST_RETURN_IF_ERROR(check_regular_file(path, what));
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) return Status(ErrorCode::kIoError, path + ": " + error.message());
  if (size > max_bytes)
    return Status(ErrorCode::kLimitExceeded, path + ": " + std::to_string(size) +
                                                 " bytes, more than a " + what + " may have (" +
                                                 std::to_string(max_bytes) + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(ErrorCode::kIoError, path + ": cannot open for reading");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  // A file that grew since file_size() is read only as far as it was; one that shrank fails.
  if (in.gcount() != static_cast<std::streamsize>(size))
    return Status(ErrorCode::kIoError, path + ": read failed");
  return text;
}

}  // namespace stereocast
