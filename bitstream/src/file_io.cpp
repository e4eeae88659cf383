// Stream files and standard input, read the same careful way: a path must name a regular file
// (a directory or device is refused by name before a byte is read), input is read in pieces,
// and the signature (spec §2.1) is checked from the first bytes, so `/dev/zero` or a PNG
// given as a stream costs eight bytes, not gigabytes.
#include <array>
#include <cstdio>
#include <cstring>
#include <utility>

#include "stereocast/bitstream.h"
#include "stereocast/container.h"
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

Result<StreamFile> StreamFile::open(const std::string& path, const ContainerReadOptions& options) {
  StreamFile file;
  file.name_ = path == "-" ? "standard input" : path;
  if (is_url(path)) {
    STEREOCAST_ASSIGN_OR_RETURN(ContainerReader reader, ContainerReader::open_url(path, options));
    file.container_ = std::make_unique<ContainerReader>(std::move(reader));
    file.container_kind_ = Container::kMpegTs;
    return file;
  }
  if (path == "-") {
    file.file_ = stdin;
  } else {
    STEREOCAST_RETURN_IF_ERROR(check_regular_file(path, "stream"));
    file.file_ = std::fopen(path.c_str(), "rb");
    if (!file.file_) return Status(ErrorCode::kIoError, path + ": cannot open for reading");
    file.owned_ = true;
  }
  // The first bytes say what carries the stream (spec/containers.md §1).
  file.head_.resize(kSniffBytes);
  std::size_t got = 0;
  while (got < file.head_.size()) {
    const std::size_t n =
        std::fread(file.head_.data() + got, 1, file.head_.size() - got, file.file_);
    if (n == 0) break;
    got += n;
  }
  if (std::ferror(file.file_)) return Status(ErrorCode::kIoError, file.name_ + ": read failed");
  file.head_.resize(got);
  const std::optional<Container> sniffed = sniff_container(file.head_);
  if (sniffed && *sniffed != Container::kScast) {
    file.container_kind_ = *sniffed;
    STEREOCAST_ASSIGN_OR_RETURN(
        ContainerReader reader,
        ContainerReader::open_file(file.file_, path != "-", std::exchange(file.head_, {}), *sniffed,
                                   file.name_));
    file.container_ = std::make_unique<ContainerReader>(std::move(reader));
  }
  return file;
}

StreamFile::StreamFile(StreamFile&& other) noexcept { *this = std::move(other); }

StreamFile& StreamFile::operator=(StreamFile&& other) noexcept {
  std::swap(file_, other.file_);
  std::swap(owned_, other.owned_);
  std::swap(name_, other.name_);
  std::swap(checked_, other.checked_);
  std::swap(head_, other.head_);
  std::swap(head_pos_, other.head_pos_);
  std::swap(container_kind_, other.container_kind_);
  std::swap(container_, other.container_);
  return *this;
}

StreamFile::~StreamFile() {
  container_.reset();  // before the file it reads
  if (owned_ && file_) std::fclose(file_);
}

Result<std::size_t> StreamFile::read(std::span<std::uint8_t> buffer) {
  if (container_) return container_->read(buffer);
  if (!checked_) {
    // The sniffed bytes hold the signature, or all the input there is.
    const std::size_t n = std::min(head_.size(), kSignature.size());
    if (std::memcmp(head_.data(), kSignature.data(), n) != 0)
      return Status(ErrorCode::kCorruptStream,
                    name_ +
                        ": not a stereocast stream (bad_signature at byte 0: the first bytes "
                        "are not 8A 53 43 41 53 54 0D 0A), nor MPEG-TS, Matroska or MP4");
    checked_ = true;
  }
  if (head_pos_ < head_.size()) {
    const std::size_t n = std::min(buffer.size(), head_.size() - head_pos_);
    std::memcpy(buffer.data(), head_.data() + head_pos_, n);
    head_pos_ += n;
    return n;
  }
  const std::size_t got = std::fread(buffer.data(), 1, buffer.size(), file_);
  if (got < buffer.size() && std::ferror(file_))
    return Status(ErrorCode::kIoError, name_ + ": read failed");
  return got;
}

bool StreamFile::at_end() const {
  if (container_) return container_->at_end();
  return head_pos_ == head_.size() && std::feof(file_) != 0;
}

std::shared_ptr<const TransportLog> StreamFile::transport() const {
  return container_ ? container_->log() : nullptr;
}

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

Result<std::vector<std::uint8_t>> read_programme_bytes(const std::string& path) {
  if (!is_url(path) && path != "-") {
    STEREOCAST_RETURN_IF_ERROR(check_regular_file(path, "stream"));
    STEREOCAST_ASSIGN_OR_RETURN(StreamFile file, StreamFile::open(path));
    // A .scast file is read as it is, so that a bad signature is the reader's to report.
    if (file.container() == Container::kScast) return read_file_bytes(path);
  }
  return read_stream_file(path);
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
