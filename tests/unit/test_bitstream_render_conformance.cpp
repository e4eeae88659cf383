// The rendering conformance point: the decoder's warp of the suite's streams stays within
// the stated bound of the committed reference renders (tests/conformance/render).
#include <gtest/gtest.h>

#include "render_poses.h"
#include "stereocast/bitstream.h"
#include "stereocast/warp.h"

namespace stereocast {
namespace {

const std::string kSuite = STEREOCAST_CONFORMANCE_DIR;

TEST(BitstreamRenderConformance, DecoderWarpIsWithinTheBoundOfTheReferenceRenders) {
  for (const conformance::RenderCase& c : conformance::render_cases()) {
    Result<std::vector<std::uint8_t>> bytes = read_file_bytes(kSuite + "/" + c.stream);
    ASSERT_TRUE(bytes.ok());
    Result<DecodedStream> s = read_stream(*bytes);
    ASSERT_TRUE(s.ok());
    ReferenceView& rv = s->units[0].views[0];
    const int w = rv.view.width(), h = rv.view.height();
    const View desired = *View::from_p(rv.view.C() + c.offset, rv.view.P(), w, h);
    const WarpedImage got = warp(*Reference::create(rv.view, rv.texture, rv.delta), desired);
    Mask covered(w, h);
    for (std::size_t i = 0; i < covered.size(); ++i)
      covered.data()[i] = got.holes.data()[i] ? 0 : 1;

    Result<std::vector<std::uint8_t>> rgb = read_file_bytes(kSuite + "/render/" + c.name + ".rgb");
    Result<std::vector<std::uint8_t>> cov =
        read_file_bytes(kSuite + "/render/" + c.name + ".covered");
    ASSERT_TRUE(rgb.ok() && cov.ok()) << c.name;
    ASSERT_EQ(rgb->size(), std::size_t(w) * h * 3);
    ASSERT_EQ(cov->size(), std::size_t(w) * h);
    Image ref_colour(w, h, 3);
    Mask ref_covered(w, h);
    std::copy(rgb->begin(), rgb->end(), ref_colour.data());
    std::copy(cov->begin(), cov->end(), ref_covered.data());
    const conformance::RenderComparison r =
        conformance::compare_render(got.colour, covered, ref_colour, ref_covered);
    EXPECT_TRUE(r.conforms()) << c.name << ": " << r.psnr_db << " dB, " << r.large_error_fraction
                              << " large errors, " << r.coverage_difference
                              << " coverage difference";
    // The bound has teeth: the same warp from a pose 0.02 further right does not conform.
    const View moved = *View::from_p(desired.C() + Vec3{0.02, 0, 0}, desired.P(), w, h);
    const WarpedImage off = warp(*Reference::create(rv.view, rv.texture, rv.delta), moved);
    Mask off_covered(w, h);
    for (std::size_t i = 0; i < off_covered.size(); ++i)
      off_covered.data()[i] = off.holes.data()[i] ? 0 : 1;
    EXPECT_FALSE(
        conformance::compare_render(off.colour, off_covered, ref_colour, ref_covered).conforms())
        << c.name;
    // The references are not trivial: most of the image is covered.
    std::size_t n = 0;
    for (std::uint8_t v : *cov) n += v;
    EXPECT_GT(double(n), 0.8 * w * h) << c.name;
  }
}

}  // namespace
}  // namespace stereocast
