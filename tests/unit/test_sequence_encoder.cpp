// SequenceEncoder's temporal step: δ is kept exactly where both views are unchanged around a
// pixel and its match, and re-estimated wherever something moved.
#include <gtest/gtest.h>

#include "stereocast/sequence_encoder.h"
#include "stereocast/synth.h"

namespace stereocast {
namespace {

std::vector<ReferenceView> rendered_pair(const synth::Scene& scene, const synth::Rig& rig) {
  std::vector<ReferenceView> views;
  for (const auto& [name, view] : {std::pair{"left", rig.left}, {"right", rig.right}}) {
    synth::Rendering r = synth::render(scene, view);
    views.push_back({name, view, std::move(r.colour), std::move(r.delta), {}});
  }
  return views;
}

TEST(SequenceEncoder, KeepsDeltaWhereNothingChangedAndOnlyThere) {
  const synth::Scene scene = synth::make_scene("boxes").value();
  const synth::Rig rig = synth::default_rig(scene, 160, 96);
  const std::vector<ReferenceView> previous = rendered_pair(scene, rig);
  // The same pictures with δ off by 5 %, and a block of the left picture changed.
  std::vector<ReferenceView> current = previous;
  for (ReferenceView& v : current)
    for (std::size_t i = 0; i < v.delta.size(); ++i) v.delta.data()[i] *= 1.05f;
  for (int y = 40; y < 60; ++y)
    for (int x = 60; x < 90; ++x)
      for (int c = 0; c < 3; ++c) current[0].texture.at(x, y, c) ^= 0x55;
  std::vector<ReferenceView> stabilised = current;
  const double kept = keep_unchanged_delta(previous, stabilised);
  EXPECT_GT(kept, 0.6);
  EXPECT_LT(kept, 0.99);
  // Far from the change: the previous δ exactly. In the changed block: the new estimate.
  EXPECT_EQ(stabilised[0].delta.at(20, 20), previous[0].delta.at(20, 20));
  EXPECT_EQ(stabilised[0].delta.at(75, 50), current[0].delta.at(75, 50));
  // Another camera: nothing is kept.
  std::vector<ReferenceView> moved = current;
  moved[1].view = View::from_p(rig.right.C() + Vec3{0.01, 0, 0}, rig.right.P(), 160, 96).value();
  EXPECT_EQ(keep_unchanged_delta(previous, moved), 0.0);
  EXPECT_EQ(moved[0].delta, current[0].delta);
}

TEST(SequenceEncoder, AStaticPairKeepsItsFirstEstimate) {
  const synth::Scene scene = synth::make_scene("slanted").value();
  const synth::Rig rig = synth::default_rig(scene, 128, 96);
  const std::vector<ReferenceView> truth = rendered_pair(scene, rig);
  SequenceEncoder encoder;
  const auto input = [&](std::size_t v) {
    return ViewInput{RigCamera{truth[v].name, truth[v].view, {}, {}}, truth[v].texture, {}};
  };
  const std::vector<ReferenceView> first = encoder.encode(input(0), input(1)).value();
  EXPECT_EQ(encoder.kept_fraction(), 0.0);
  const std::vector<ReferenceView> second = encoder.encode(input(0), input(1)).value();
  // All but the pixels whose match falls outside the other view.
  EXPECT_GT(encoder.kept_fraction(), 0.8);
  std::size_t same = 0;
  for (std::size_t i = 0; i < first[0].delta.size(); ++i)
    same += first[0].delta.data()[i] == second[0].delta.data()[i];
  EXPECT_GT(double(same), 0.9 * double(first[0].delta.size()));
}

}  // namespace
}  // namespace stereocast
