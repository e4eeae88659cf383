// stereocast as a library: encode a rectified pair into a stream, receive it, and synthesise
// the view of a camera half-way between the two. The README shows this program.
//
//   library_example LEFT.png RIGHT.png OUT.png
#include <cstdio>

#include "stereocast/bitstream.h"
#include "stereocast/composite.h"
#include "stereocast/encoder.h"
#include "stereocast/image_io.h"
#include "stereocast/unit_references.h"
using namespace stereocast;

int main(int argc, char** argv) {
  if (argc != 4) return std::fprintf(stderr, "usage: %s LEFT RIGHT OUT.png\n", argv[0]), 2;
  Result<Image> left_image = read_image(argv[1]), right_image = read_image(argv[2]);
  if (!left_image.ok() || !right_image.ok())
    return std::fprintf(stderr, "cannot read the pair\n"), 2;
  const int w = left_image->width(), h = left_image->height();

  // Encode (default cameras: f = width, centres 1 unit apart) into a stream.
  ViewInput left{default_left_camera(w, h), *left_image, {}};
  ViewInput right{default_right_camera(w, h), *right_image, {}};
  Result<std::vector<ReferenceView>> views = encode_frame(left, right, EncoderOptions{});
  if (!views.ok()) return std::fprintf(stderr, "%s\n", views.status().to_string().c_str()), 1;
  AccessUnit unit;
  unit.views = std::move(*views);
  StreamWriter writer{StreamOptions{}};
  if (!writer.add(unit).ok()) return 1;
  const std::vector<std::uint8_t> stream = writer.finish();

  // Receive it: the view of a camera half-way between the two.
  Result<DecodedStream> decoded = read_stream(stream);
  if (!decoded.ok()) return 1;
  Result<UnitReferences> refs = prepare_references(std::move(decoded->units.front()));
  if (!refs.ok()) return 1;
  const Reference* references[] = {&refs->references[0], &refs->references[1]};
  WarpedImage eye;
  SynthesisScratch scratch;
  synthesize_view(references, View::pinhole(w, h, w, {0.5, 0, 0}).value(), WarpOptions{}, eye,
                  scratch);
  std::printf("%zu stream bytes; %.2f%% of the view filled from the background side\n",
              stream.size(), 100 * eye.hole_fraction());
  return write_image(argv[3], eye.colour).ok() ? 0 : 1;
}
