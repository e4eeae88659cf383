// The benchmarks' input: a synthetic reference pair with exact δ and a viewer's two eyes.
#pragma once

#include <memory>
#include <string>

#include "stereocast/synth.h"
#include "stereocast/warp.h"

namespace stereocast::bench {

struct BenchScene {
  int width = 0, height = 0;
  std::unique_ptr<Reference> left, right;  // the default rig of the "occluders" scene
  View left_eye, right_eye;                // pinhole eyes between the references
};

// The eyes sit 0.84 scene units apart (a 63 mm IPD at the default placement's scale of
// ~75 mm per unit), slightly raised and forward of the references' baseline: each eye is
// 0.13 units from its nearest reference, as a seated viewer leaning in would be.
inline BenchScene make_bench_scene(int width, int height) {
  const synth::Scene scene = synth::make_scene("occluders").value();
  const synth::Rig rig = synth::default_rig(scene, width, height);
  synth::Rendering l = synth::render(scene, rig.left);
  synth::Rendering r = synth::render(scene, rig.right);
  BenchScene s{width,
               height,
               std::make_unique<Reference>(
                   Reference::create(rig.left, std::move(l.colour), std::move(l.delta)).value()),
               std::make_unique<Reference>(
                   Reference::create(rig.right, std::move(r.colour), std::move(r.delta)).value()),
               View::pinhole(width, height, width, {0.08, 0.04, 0.1}).value(),
               View::pinhole(width, height, width, {0.92, 0.04, 0.1}).value()};
  return s;
}

}  // namespace stereocast::bench
