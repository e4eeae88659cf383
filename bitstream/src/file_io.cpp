#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>

#include "stereocast/bitstream.h"

namespace stereocast {

Status write_stream_file(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  if (path == "-") {
    std::cout.write(reinterpret_cast<const char*>(bytes.data()),
                    static_cast<std::streamsize>(bytes.size()));
    std::cout.flush();
    if (!std::cout) return {ErrorCode::kIoError, "cannot write the stream to standard output"};
    return {};
  }
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) return {ErrorCode::kIoError, path + ": cannot open for writing"};
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  f.close();
  if (!f) return {ErrorCode::kIoError, path + ": write failed"};
  return {};
}

Result<std::vector<std::uint8_t>> read_file_bytes(const std::string& path) {
  std::vector<std::uint8_t> bytes;
  if (path == "-") {
    std::cin >> std::noskipws;
    bytes.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
    if (std::cin.bad()) return Status(ErrorCode::kIoError, "cannot read standard input");
    return bytes;
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) return Status(ErrorCode::kIoError, path + ": cannot open for reading");
  bytes.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  if (f.bad()) return Status(ErrorCode::kIoError, path + ": read failed");
  return bytes;
}

}  // namespace stereocast
