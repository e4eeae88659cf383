// From a decoded access unit to what the warp engine renders from.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "stereocast/access_unit.h"
#include "stereocast/exposure.h"
#include "stereocast/warp.h"

namespace stereocast {

struct UnitReferences {
  std::uint64_t index = 0;
  std::int64_t timestamp = 0;
  std::vector<std::string> names;
  std::vector<Reference> references;         // the unit's views, planes moved in (no copy)
  std::vector<ExposureCorrection> exposure;  // applied to each view: identity for view 0
  std::optional<Placement> placement;
  std::optional<ViewingZone> zone;  // declared by the stream (spec/bitstream.md §8.1)
};

// Takes the unit's planes. With `compensate_exposure`, every view after the first has its
// texture corrected to view 0's exposure (fit_exposure between the references only).
// kSizeMismatch / kInvalidArgument (naming the view) for planes that do not fit their view.
Result<UnitReferences> prepare_references(AccessUnit unit, bool compensate_exposure = true);

}  // namespace stereocast
