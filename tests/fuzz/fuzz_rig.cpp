// libFuzzer target for the rig reader (spec/rig.md): any bytes must be read, or refused with a
// Status, without a crash, a sanitizer report or a hang; and a rig the reader accepts must come
// back from the writer as the same cameras.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "stereocast/rig_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stereocast;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const Result<std::vector<RigCamera>> rig = parse_rig(text, "fuzz");
  if (!rig.ok()) return 0;
  const Result<std::vector<RigCamera>> again = parse_rig(rig_to_json(*rig), "written");
  bool same = again.ok() && again->size() == rig->size();
  for (std::size_t i = 0; same && i < rig->size(); ++i)
    same = (*again)[i].name == (*rig)[i].name && (*again)[i].view.P() == (*rig)[i].view.P() &&
           (*again)[i].view.C() == (*rig)[i].view.C();
  if (!same) {
    std::fprintf(stderr, "a rig read back differently after writing: %s\n",
                 again.ok() ? "other cameras" : again.status().to_string().c_str());
    std::abort();
  }
  return 0;
}
