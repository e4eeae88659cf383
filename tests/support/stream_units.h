// Streams the bitstream tests build from units.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "stereocast/bitstream.h"

namespace stereocast::testing {

// The stream of `units`, each of which must be accepted by the writer.
inline std::vector<std::uint8_t> write_units(const std::vector<AccessUnit>& units,
                                             StreamOptions o = {}) {
  StreamWriter writer(o);
  for (const AccessUnit& u : units) EXPECT_TRUE(writer.add(u).ok());
  return writer.finish();
}

}  // namespace stereocast::testing
