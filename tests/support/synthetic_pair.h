// A synthetic scene seen by its default rig: both references rendered with exact δ.
#pragma once

#include <string>

#include "stereocast/synth.h"
#include "stereocast/warp.h"

namespace stereocast::testing {

struct SyntheticPair {
  synth::Scene scene;
  synth::Rig rig;
  Reference left, right;
};

inline SyntheticPair synthetic_pair(const std::string& scene_name, int width, int height) {
  synth::Scene scene = synth::make_scene(scene_name).value();
  const synth::Rig rig = synth::default_rig(scene, width, height);
  synth::Rendering l = synth::render(scene, rig.left), r = synth::render(scene, rig.right);
  Reference left = Reference::create(rig.left, std::move(l.colour), std::move(l.delta)).value();
  Reference right = Reference::create(rig.right, std::move(r.colour), std::move(r.delta)).value();
  return {std::move(scene), rig, std::move(left), std::move(right)};
}

}  // namespace stereocast::testing
