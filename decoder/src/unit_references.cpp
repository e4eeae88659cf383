#include "stereocast/unit_references.h"

#include <utility>

namespace stereocast {

Result<UnitReferences> prepare_references(AccessUnit unit, bool compensate_exposure) {
  UnitReferences out;
  out.index = unit.index;
  out.timestamp = unit.timestamp;
  out.placement = unit.placement;
  out.zone = unit.zone;
  for (ReferenceView& v : unit.views) {
    Result<Reference> ref =
        Reference::create(std::move(v.view), std::move(v.texture), std::move(v.delta));
    if (ref.ok() && v.occlusion) {
      const Status s =
          ref->set_occlusion_layer(std::move(v.occlusion->colour), std::move(v.occlusion->delta));
      if (!s.ok()) ref = s;
    }
    if (!ref.ok())
      return Status(ref.status().code(), "view '" + v.name + "': " + ref.status().message());
    out.names.push_back(v.name);
    out.references.push_back(std::move(*ref));
    out.exposure.emplace_back();
  }
  if (compensate_exposure) {
    for (std::size_t i = 1; i < out.references.size(); ++i) {
      out.exposure[i] = fit_exposure(out.references[0], out.references[i]);
      if (out.exposure[i].samples > 0)
        out.references[i] = apply_exposure(std::move(out.references[i]), out.exposure[i]);
    }
  }
  return out;
}

}  // namespace stereocast
