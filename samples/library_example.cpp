// stereocast as a library: encode a rectified pair into a stream, receive it through the
// Decoder, and synthesise the view of a camera half-way between the two. The README shows
// this program; ctest `library_example.matches_decoder` checks that its image is, bit for bit,
// what stereocast-dec renders from the same stream.
//
//   library_example LEFT.png RIGHT.png OUT.png [STREAM.scast]
#include <cstdio>

#include "stereocast/bitstream.h"
#include "stereocast/decoder.h"
#include "stereocast/encoder.h"
#include "stereocast/image_io.h"
using namespace stereocast;

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5)
    return std::fprintf(stderr, "usage: %s LEFT RIGHT OUT.png [STREAM.scast]\n", argv[0]), 2;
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
  if (argc == 5 && !write_stream_file(argv[4], stream).ok()) return 1;

  // Receive it: the view of a camera half-way between the two.
  Decoder decoder;
  decoder.push(stream);
  decoder.close();
  if (!decoder.next_unit().value_or(false)) return std::fprintf(stderr, "no unit\n"), 1;
  const View halfway[] = {View::pinhole(w, h, w, {0.5, 0, 0}).value()};
  WarpedImage eye[1];
  decoder.render(halfway, eye);
  std::printf("%zu stream bytes; %.2f%% of the view filled from the background side\n",
              stream.size(), 100 * eye[0].hole_fraction());
  return write_image(argv[3], eye[0].colour).ok() ? 0 : 1;
}
