// Damage costs only the damaged access unit: bit flips and cuts at many places in a
// multi-unit stream; intact units decode to identical planes, the rest are reported.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <set>

#include "conformance_scene.h"
#include "stereocast/bitstream.h"

namespace stereocast {
namespace {

constexpr int kUnits = 8;

struct Reference {
  std::vector<std::uint8_t> bytes;
  std::vector<std::uint64_t> unit_start;  // offset of each unit's SYNC; then bytes.size()
  std::vector<AccessUnit> decoded;
};

const Reference& reference() {
  static const Reference ref = [] {
    StreamOptions o;
    o.header_interval = 1;  // every unit carries its header: each unit is independent
    StreamWriter w(o);
    for (int i = 0; i < kUnits; ++i) {
      if (i == 5) o.texture = TextureCoding::kJpeg;
      EXPECT_TRUE(w.add(conformance::make_unit(24, 16, 2, i, 100 * i)).ok());
    }
    Reference r;
    r.bytes = w.finish();
    Result<DecodedStream> s = read_stream(r.bytes);
    EXPECT_TRUE(s.ok() && s->errors.empty());
    for (const UnitInfo& info : s->unit_info) r.unit_start.push_back(info.offset);
    r.unit_start.push_back(r.bytes.size());
    r.decoded = s->units;
    return r;
  }();
  return ref;
}

// The units whose bytes [start, next start) intersect [from, to).
std::set<std::uint64_t> touched(std::uint64_t from, std::uint64_t to) {
  const Reference& ref = reference();
  std::set<std::uint64_t> out;
  for (int i = 0; i < kUnits; ++i)
    if (from < ref.unit_start[i + 1] && to > ref.unit_start[i]) out.insert(i);
  return out;
}

// Every decoded unit identical to the reference; exactly the untouched units decoded;
// an error for the damage.
void check(const std::vector<std::uint8_t>& damaged, const std::set<std::uint64_t>& hit,
           const std::string& what) {
  const Reference& ref = reference();
  Result<DecodedStream> s = read_stream(damaged);
  std::set<std::uint64_t> got;
  if (s.ok()) {
    for (const AccessUnit& u : s->units) {
      ASSERT_LT(u.index, std::uint64_t{kUnits}) << what;
      const AccessUnit& r = ref.decoded[u.index];
      for (std::size_t v = 0; v < r.views.size(); ++v) {
        ASSERT_EQ(u.views[v].texture, r.views[v].texture) << what;
        ASSERT_EQ(std::memcmp(u.views[v].delta.data(), r.views[v].delta.data(),
                              r.views[v].delta.size() * 4),
                  0)
            << what;
      }
      got.insert(u.index);
    }
    EXPECT_FALSE(s->errors.empty()) << what;
  }
  std::set<std::uint64_t> expected;
  for (std::uint64_t i = 0; i < kUnits; ++i)
    if (!hit.count(i)) expected.insert(i);
  EXPECT_EQ(got, expected) << what;
}

TEST(BitstreamCorruption, BitFlipsCostOnlyTheirUnit) {
  const Reference& ref = reference();
  std::mt19937 rng(1);
  for (std::size_t at = 0; at < ref.bytes.size(); at += 1 + rng() % 23) {
    auto damaged = ref.bytes;
    damaged[at] ^= std::uint8_t(1u << (rng() % 8));
    check(damaged, touched(at, at + 1), "flip at " + std::to_string(at));
  }
}

TEST(BitstreamCorruption, CutsCostOnlyTheUnitsTheyTouch) {
  const Reference& ref = reference();
  std::mt19937 rng(2);
  for (int trial = 0; trial < 400; ++trial) {
    const std::size_t from = 8 + rng() % (ref.bytes.size() - 8);
    const std::size_t to = std::min(ref.bytes.size(), from + 1 + rng() % 3000);
    auto damaged = ref.bytes;
    damaged.erase(damaged.begin() + from, damaged.begin() + to);
    std::set<std::uint64_t> hit = touched(from, to);
    // A cut exactly from one unit start to another removes whole units and damages none.
    const bool aligned = std::count(ref.unit_start.begin(), ref.unit_start.end(), from) &&
                         std::count(ref.unit_start.begin(), ref.unit_start.end(), to);
    if (aligned) continue;
    check(damaged, hit, "cut [" + std::to_string(from) + ", " + std::to_string(to) + ")");
  }
}

TEST(BitstreamCorruption, TruncationKeepsEveryCompleteUnit) {
  const Reference& ref = reference();
  for (std::size_t n = ref.unit_start[1] + 1; n < ref.bytes.size(); n += 97) {
    std::vector<std::uint8_t> cut(ref.bytes.begin(), ref.bytes.begin() + n);
    check(cut, touched(n, ref.bytes.size()), "truncated to " + std::to_string(n));
  }
}

}  // namespace
}  // namespace stereocast
