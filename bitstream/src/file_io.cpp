// Stream files and standard input, read the same careful way: a path must name a regular file
// (a directory or device is refused by name before a byte is read), input is read in pieces,
// and the signature (spec §2.1) is checked from the first bytes, so `/dev/zero` or a PNG
// given as a stream costs eight bytes, not gigabytes.
#include <array>
#include <cstdio>
#include <cstring>
#include <utility>

#include "stereocast/bitstream.h"
#include "stereocast/input_file.h"
#include "stereocast/stream_file.h"

namespace stereocast {
namespace {

constexpr std::array<std::uint8_t, 8> kSignature = {0x8A, 'S', 'C', 'A', 'S', 'T', '\r', '\n'};

}  // namespace

Status write_stream_file(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  const bool to_stdout = path == "-";
  std::FILE* f = to_stdout ? stdout : std::fopen(path.c_str(), "wb");
  const std::string name = to_stdout ? "standard output" : path;
  if (!f) return {ErrorCode::kIoError, name + ": cannot open for writing"};
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const bool closed = to_stdout ? std::fflush(f) == 0 : std::fclose(f) == 0;
  if (!written || !closed) return {ErrorCode::kIoError, name + ": write failed (disk full?)"};
  return {};
}

Result<StreamFile> StreamFile::open(const std::string& path) {
  StreamFile file;
  file.name_ = path == "-" ? "standard input" : path;
  if (path == "-") {
    file.file_ = stdin;
    return file;
  }
  STEREOCAST_RETURN_IF_ERROR(check_regular_file(path, "stream"));
  file.file_ = std::fopen(path.c_str(), "rb");
  if (!file.file_) return Status(ErrorCode::kIoError, path + ": cannot open for reading");
  file.owned_ = true;
  return file;
}

StreamFile::StreamFile(StreamFile&& other) noexcept { *this = std::move(other); }

StreamFile& StreamFile::operator=(StreamFile&& other) noexcept {
  std::swap(file_, other.file_);
  std::swap(owned_, other.owned_);
  std::swap(name_, other.name_);
  std::swap(checked_, other.checked_);
  std::swap(head_, other.head_);
  return *this;
}

StreamFile::~StreamFile() {
  if (owned_ && file_) std::fclose(file_);
}

Result<std::size_t> StreamFile::read(std::span<std::uint8_t> buffer) {
  // Until the signature has been seen, read only as far as it, so that it is checked first.
  const std::size_t want =
      checked_ ? buffer.size() : std::min(buffer.size(), kSignature.size() - head_.size());
  const std::size_t got = std::fread(buffer.data(), 1, want, file_);
  if (got < want && std::ferror(file_)) return Status(ErrorCode::kIoError, name_ + ": read failed");
  if (!checked_) {
    head_.insert(head_.end(), buffer.begin(), buffer.begin() + std::ptrdiff_t(got));
    if (std::memcmp(head_.data(), kSignature.data(), head_.size()) != 0)
      return Status(ErrorCode::kCorruptStream,
                    name_ +
                        ": not a stereocast stream (bad_signature at byte 0: the first bytes "
                        "are not 8A 53 43 41 53 54 0D 0A)");
    checked_ = head_.size() == kSignature.size();
  }
  return got;
}

bool StreamFile::at_end() const { return std::feof(file_) != 0; }

Result<std::vector<std::uint8_t>> read_stream_file(const std::string& path) {
  STEREOCAST_ASSIGN_OR_RETURN(StreamFile file, StreamFile::open(path));
  std::vector<std::uint8_t> bytes;
  std::vector<std::uint8_t> piece(1 << 16);
  while (true) {
    STEREOCAST_ASSIGN_OR_RETURN(const std::size_t got, file.read(piece));
    if (got == 0 && file.at_end()) break;
    bytes.insert(bytes.end(), piece.begin(), piece.begin() + std::ptrdiff_t(got));
  }
  return bytes;
}

Result<std::vector<std::uint8_t>> read_file_bytes(const std::string& path) {
  if (path == "-") return read_stream_file(path);
  STEREOCAST_RETURN_IF_ERROR(check_regular_file(path, "file"));
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Status(ErrorCode::kIoError, path + ": cannot open for reading");
  std::vector<std::uint8_t> bytes;
  std::uint8_t piece[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(piece, 1, sizeof piece, f)) > 0)
    bytes.insert(bytes.end(), piece, piece + got);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) return Status(ErrorCode::kIoError, path + ": read failed");
  return bytes;
}

}  // namespace stereocast
