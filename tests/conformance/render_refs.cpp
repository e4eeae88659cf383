// stereocast-conformance-render OUTDIR: the reference renders of the rendering conformance
// point: view 0 of unit 0 of each listed stream, warped by the decoder's default warp to
// each pose; colour as raw RGB (spec/bitstream.md §9.1 layout) and coverage as one byte per
// pixel (1 = covered).
#include <cmath>
#include <iostream>

#include "render_poses.h"
#include "stereocast/bitstream.h"
#include "stereocast/warp.h"

int main(int argc, char** argv) {
  using namespace stereocast;
  if (argc != 3) {
    std::cerr << "usage: stereocast-conformance-render SUITE_DIR OUTDIR\n";
    return 2;
  }
  const std::string suite = argv[1], out = argv[2];
  for (const conformance::RenderCase& c : conformance::render_cases()) {
    Result<std::vector<std::uint8_t>> bytes = read_file_bytes(suite + "/" + c.stream);
    if (!bytes.ok()) {
      std::cerr << bytes.status().message() << "\n";
      return 2;
    }
    Result<DecodedStream> s = read_stream(*bytes);
    if (!s.ok()) return 2;
    ReferenceView& rv = s->units[0].views[0];
    const View desired =
        *View::from_p(rv.view.C() + c.offset, rv.view.P(), rv.view.width(), rv.view.height());
    Result<Reference> ref = Reference::create(rv.view, rv.texture, rv.delta);
    if (!ref.ok()) return 2;
    const WarpedImage w = warp(*ref, desired);
    std::vector<std::uint8_t> covered(w.holes.size());
    for (std::size_t i = 0; i < covered.size(); ++i) covered[i] = w.holes.data()[i] ? 0 : 1;
    if (!write_stream_file(out + "/" + c.name + ".rgb",
                           {w.colour.data(), w.colour.data() + w.colour.size()})
             .ok() ||
        !write_stream_file(out + "/" + c.name + ".covered", covered).ok())
      return 2;
  }
  std::cout << "conformance-render: " << conformance::render_cases().size() << " renders in " << out
            << "\n";
  return 0;
}
