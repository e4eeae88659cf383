// Streams the bitstream tests build from units.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <optional>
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

// Reads `bytes` giving every unit's planes back (StreamReader::recycle) after scribbling over
// them, and expects exactly the planes of a reader that allocates afresh.
inline void expect_recycled_planes_decode_alike(const std::vector<std::uint8_t>& bytes) {
  const DecodedStream fresh = read_stream(bytes).value();
  StreamReader reader;
  reader.push(bytes);
  reader.close();
  std::size_t n = 0;
  while (std::optional<DecodedUnit> u = reader.next()) {
    ASSERT_LT(n, fresh.units.size());
    for (std::size_t v = 0; v < u->unit.views.size(); ++v) {
      EXPECT_EQ(u->unit.views[v].texture, fresh.units[n].views[v].texture) << n;
      // NaN never equals itself: compare the bytes.
      const DeltaMap &a = u->unit.views[v].delta, &b = fresh.units[n].views[v].delta;
      ASSERT_EQ(a.size(), b.size());
      EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0) << n;
      u->unit.views[v].texture.fill(77);
      u->unit.views[v].delta.fill(-3.0f);
      reader.recycle(std::move(u->unit.views[v].texture));
      reader.recycle(std::move(u->unit.views[v].delta));
    }
    ++n;
  }
  EXPECT_EQ(n, fresh.units.size());
  EXPECT_TRUE(reader.errors().empty());
}

}  // namespace stereocast::testing
