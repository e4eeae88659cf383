// Opening the files a user names, the same way everywhere: a path that is missing, a directory,
// a device or a FIFO is refused by name before anything is read, and a text file is read only
// up to a size that no valid file of its kind reaches, so `/dev/zero` or a mistyped path to a
// video costs an error, not gigabytes. Standard input ("-") is left to the stream readers.
#pragma once

#include <cstdint>
#include <string>

#include "stereocast/status.h"

namespace stereocast {

// kIoError unless `path` names an existing regular file (after following symlinks):
// "PATH: no such file", "PATH: is a directory", "PATH: not a regular file (a device or pipe)".
// `what` says what the file was for ("rig file", "image"), for the message.
Status check_regular_file(const std::string& path, const std::string& what);

// The whole of a regular text file of at most `max_bytes` (kLimitExceeded beyond, naming the
// path and the limit; kIoError as check_regular_file, or when reading fails).
Result<std::string> read_text_file(const std::string& path, const std::string& what,
                                   std::uint64_t max_bytes);

// Text inputs (rig, display and track files) are small; 64 MiB is far beyond any real one
// (a 120 Hz track of an hour is about 30 MB) and still quick to refuse.
inline constexpr std::uint64_t kMaxTextFileBytes = std::uint64_t{64} << 20;

}  // namespace stereocast
