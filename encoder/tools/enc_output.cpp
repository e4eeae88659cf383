#include "enc_output.h"

namespace stereocast::enc_tool {

Result<ProgrammeOutput> ProgrammeOutput::open(const std::string& path, const std::string& forced,
                                              const std::string& send_log) {
  ProgrammeOutput out;
  out.path_ = path;
  Container container = Container::kScast;
  if (!forced.empty()) {
    const std::optional<Container> c = parse_container(forced);
    if (!c)
      return Status(ErrorCode::kInvalidArgument,
                    "--container takes scast, ts, mkv or mp4, not '" + forced + "'");
    container = *c;
  } else if (path != "-") {
    STEREOCAST_ASSIGN_OR_RETURN(container, container_for_path(path));
  }
  if (container == Container::kScast) return out;
  out.live_ = is_url(path);
  ContainerWriterOptions options;
  options.live = out.live_;
  options.send_log = send_log;
  STEREOCAST_ASSIGN_OR_RETURN(ContainerWriter writer,
                              ContainerWriter::open(path, container, options));
  out.container_.emplace(std::move(writer));
  return out;
}

Status ProgrammeOutput::after_add(StreamWriter& writer) {
  if (!container_) return Status::Ok();
  const std::vector<std::uint8_t> ready = writer.take();
  bytes_ += ready.size();
  return container_->write(ready);
}

Result<std::uint64_t> ProgrammeOutput::finish(StreamWriter& writer) {
  const std::vector<std::uint8_t> rest = writer.finish();
  STEREOCAST_RETURN_IF_ERROR(writer.status());
  bytes_ += rest.size();
  if (!container_) {
    STEREOCAST_RETURN_IF_ERROR(write_stream_file(path_, rest));
    return bytes_;
  }
  STEREOCAST_RETURN_IF_ERROR(container_->write(rest));
  STEREOCAST_RETURN_IF_ERROR(container_->finish());
  return bytes_;
}

}  // namespace stereocast::enc_tool
