// stereocast-mux IN OUT: a programme from one carrier to another — .scast, MPEG-TS, Matroska,
// MP4 (spec/containers.md) — the elementary stream unchanged, byte for byte.
//
// Exit codes: 0 ok; 1 usage; 2 unreadable input (missing, not a stream or a container that
// carries one, damaged where a container needs it whole); 3 output failure.
#include <iostream>
#include <string>

#include "help_or_version.h"
#include "stereocast/bitstream.h"
#include "stereocast/container.h"

#ifndef STEREOCAST_VERSION
#define STEREOCAST_VERSION "0"
#endif

namespace {

using namespace stereocast;

constexpr const char* kUsage =
    "usage: stereocast-mux [--container scast|ts|mkv|mp4] IN OUT\n"
    "Moves a stereocast programme between .scast and the containers that carry it:\n"
    "MPEG-TS (.ts), Matroska (.mkv), MP4 (.mp4), the container chosen by OUT's extension\n"
    "(or --container). IN's kind is sniffed from its first bytes. The stream comes out byte\n"
    "for byte; the base view is an ordinary HEVC track (spec/containers.md).\n"
    "  stereocast-mux programme.scast programme.ts\n"
    "  stereocast-mux programme.ts programme.scast\n"
    "Exit status: 0 ok, 1 usage, 2 unreadable or damaged input, 3 output failure.\n";

int fail(int code, const Status& status) {
  std::cerr << "stereocast-mux: " << status.message() << "\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  std::string in, out, forced;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (const std::optional<int> answered = stereocast::tools::help_or_version(
            a, kUsage, std::string("stereocast-mux ") + STEREOCAST_VERSION))
      return *answered;
    if (a == "--container" && i + 1 < argc) {
      forced = argv[++i];
    } else if (in.empty() && (a == "-" || a.rfind("--", 0) != 0)) {
      in = a;
    } else if (out.empty() && (a == "-" || a.rfind("--", 0) != 0)) {
      out = a;
    } else {
      std::cerr << "stereocast-mux: unexpected argument '" << a << "'\n" << kUsage;
      return 1;
    }
  }
  if (in.empty() || out.empty()) {
    std::cerr << "stereocast-mux: give IN and OUT\n" << kUsage;
    return 1;
  }
  if (in == out && in != "-") return fail(1, {ErrorCode::kInvalidArgument, "OUT is IN"});
  Result<Container> container =
      forced.empty() ? container_for_path(out)
                     : Result<Container>(Status(ErrorCode::kInvalidArgument,
                                                "--container takes scast, ts, mkv or mp4"));
  if (!forced.empty())
    if (const std::optional<Container> c = parse_container(forced)) container = *c;
  if (!container.ok()) return fail(1, container.status());
  Result<std::vector<std::uint8_t>> bytes = read_programme_bytes(in);
  if (!bytes.ok()) return fail(2, bytes.status());
  if (*container == Container::kScast) {
    const Status written = write_stream_file(out, *bytes);
    return written.ok() ? 0 : fail(3, written);
  }
  Result<ContainerWriter> writer = ContainerWriter::open(out, *container);
  if (!writer.ok()) return fail(3, writer.status());
  Status muxed = writer->write(*bytes);
  if (muxed.ok()) muxed = writer->finish();
  if (!muxed.ok())
    return fail(muxed.code() == ErrorCode::kIoError ? 3 : 2,
                Status(muxed.code(), in + ": " + muxed.message()));
  std::cout << out << ": " << writer->units() << " units in " << container_name(*container) << "\n";
  return 0;
}
