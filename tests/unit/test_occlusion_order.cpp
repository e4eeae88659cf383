// The occlusion-compatible enumeration, checked against the definition of visibility: of two
// reference samples that land on one ray from the desired centre, the nearer must be painted
// last. Samples are compared before rounding to pixels, so pixels where a shrinking warp
// merges samples of different rays are not counted (either answer is right there).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <unordered_map>
#include <vector>

#include "stereocast/warp.h"

namespace stereocast {
namespace {

// A reference sample as the order sees it: a point of the reference image with a δ.
struct OrderedSample {
  double x, y, delta;
  long sequence;  // position in the paint order
};

// A random δ field with real depth complexity: a slanted background with near blobs and
// bars in front of it, and a few points at infinity.
DeltaMap random_scene(std::mt19937& rng, int w, int h) {
  std::uniform_real_distribution<double> uni(0, 1);
  DeltaMap delta(w, h);
  const double base = 0.05 + 0.2 * uni(rng), gx = 0.002 * (uni(rng) - 0.5),
               gy = 0.002 * (uni(rng) - 0.5);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) delta.at(x, y) = static_cast<float>(base + gx * x + gy * y);
  const int blobs = 3 + static_cast<int>(uni(rng) * 6);
  for (int b = 0; b < blobs; ++b) {
    const double cx = uni(rng) * w, cy = uni(rng) * h, r = 2 + uni(rng) * w / 5.0;
    const double near = 0.4 + 2.0 * uni(rng);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (std::hypot(x - cx, y - cy) < r)
          delta.at(x, y) = static_cast<float>(near + 0.01 * (x - cx));
  }
  for (int i = 0; i < w * h / 50; ++i)
    delta.at(static_cast<int>(uni(rng) * w), static_cast<int>(uni(rng) * h)) = 0.0f;
  return delta;
}

// A desired centre of one of the cases the order must handle.
Vec3 random_desired_centre(std::mt19937& rng, int trial) {
  std::uniform_real_distribution<double> uni(-1, 1);
  const Vec3 lateral{uni(rng) * 2, uni(rng) * 2, 0};
  switch (trial % 5) {
    case 0:
      return lateral + Vec3{0, 0, 0.5 + std::abs(uni(rng))};  // in front, epipole in view
    case 1:
      return lateral + Vec3{0, 0, -0.5 - std::abs(uni(rng))};  // behind the reference
    case 2:
      return lateral;  // beside: ew = 0 exactly
    case 3:
      return Vec3{uni(rng) * 4, uni(rng) * 4, 0.05 * uni(rng)};  // epipole far outside
    default:
      return Vec3{uni(rng) * 0.3, uni(rng) * 0.3, uni(rng) * 0.3};
  }
}

// Counts pairs of samples that land within `ray_tolerance_px` of one another in the desired
// view (one ray from C'), at clearly different distances, painted in the wrong order.
// `pairs_checked` counts the true occlusions seen.
long count_order_violations(const std::vector<OrderedSample>& samples, const WarpPlan& plan,
                            const View& desired, long& pairs_checked) {
  struct Landed {
    double u, v, delta_prime;
    long sequence;
  };
  std::unordered_map<long, std::vector<Landed>> by_pixel;
  for (const OrderedSample& s : samples) {
    const Vec3 xh = plan.warp(s.x, s.y, s.delta);
    if (!(xh.z > 0)) continue;
    const double u = xh.x / xh.z, v = xh.y / xh.z;
    if (u < 0 || v < 0 || u >= desired.width() || v >= desired.height()) continue;
    by_pixel[static_cast<long>(v) * desired.width() + static_cast<long>(u)].push_back(
        {u, v, s.delta / xh.z, s.sequence});
  }
  constexpr double ray_tolerance_px = 0.1;
  long violations = 0;
  for (const auto& [pixel, landed] : by_pixel) {
    for (std::size_t i = 0; i < landed.size(); ++i) {
      for (std::size_t j = i + 1; j < landed.size(); ++j) {
        const Landed& a = landed[i];
        const Landed& b = landed[j];
        if (std::abs(a.u - b.u) > ray_tolerance_px || std::abs(a.v - b.v) > ray_tolerance_px)
          continue;
        const double hi = std::max(a.delta_prime, b.delta_prime);
        const double lo = std::min(a.delta_prime, b.delta_prime);
        if (!(hi > 1.05 * lo)) continue;  // one surface, or merged: not an occlusion
        ++pairs_checked;
        const Landed& nearer = a.delta_prime > b.delta_prime ? a : b;
        const Landed& farther = a.delta_prime > b.delta_prime ? b : a;
        if (nearer.sequence < farther.sequence) ++violations;
      }
    }
  }
  return violations;
}

std::vector<OrderedSample> pixel_samples(const OcclusionOrder& order, const DeltaMap& delta) {
  std::vector<OrderedSample> samples;
  order.for_each([&](int x, int y) {
    samples.push_back({double(x), double(y), double(delta.at(x, y)), long(samples.size())});
  });
  return samples;
}

// Facets stand for their centres, with the mean δ of their corners.
std::vector<OrderedSample> facet_samples(const OcclusionOrder& order, const DeltaMap& delta) {
  std::vector<OrderedSample> samples;
  order.for_each([&](int i, int j) {
    const double d =
        (delta.at(i, j) + delta.at(i + 1, j) + delta.at(i, j + 1) + delta.at(i + 1, j + 1)) / 4.0;
    samples.push_back({i + 0.5, j + 0.5, d, long(samples.size())});
  });
  return samples;
}

OcclusionOrder reversed(OcclusionOrder order) {
  std::reverse(order.rows.begin(), order.rows.end());
  std::reverse(order.columns.begin(), order.columns.end());
  for (auto* runs : {&order.rows, &order.columns})
    for (IndexRun& r : *runs) r = {r.end - r.step, r.begin - r.step, -r.step};
  return order;
}

struct OrderTrial {
  View reference, desired;
  DeltaMap delta;
};

OrderTrial make_trial(std::mt19937& rng, int trial) {
  const int w = 96, h = 72;
  View reference = View::pinhole(w, h, 90, {0, 0, 0}).value();
  View desired = View::pinhole(w, h, 90, random_desired_centre(rng, trial)).value();
  return {reference, desired, random_scene(rng, w, h)};
}

void check_orders(bool facets) {
  std::mt19937 rng(facets ? 2024 : 1995);
  long total_pairs = 0, reversed_violations = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const OrderTrial t = make_trial(rng, trial);
    const WarpPlan plan = WarpPlan::create(t.reference, t.desired);
    const int w = t.reference.width(), h = t.reference.height();
    const OcclusionOrder order = facets ? OcclusionOrder::for_facets(plan.epipole, w, h)
                                        : OcclusionOrder::for_pixels(plan.epipole, w, h);
    const auto samples_of = [&](const OcclusionOrder& o) {
      return facets ? facet_samples(o, t.delta) : pixel_samples(o, t.delta);
    };
    const std::vector<OrderedSample> samples = samples_of(order);
    const long expected_count = facets ? long(w - 1) * (h - 1) : long(w) * h;
    ASSERT_EQ(long(samples.size()), expected_count) << "every sample exactly once";
    long pairs = 0, unused = 0;
    EXPECT_EQ(count_order_violations(samples, plan, t.desired, pairs), 0)
        << "trial " << trial << " epipole (" << plan.epipole.x << ", " << plan.epipole.y << ", "
        << plan.epipole.z << ")";
    total_pairs += pairs;
    reversed_violations +=
        count_order_violations(samples_of(reversed(order)), plan, t.desired, unused);
  }
  // The check has teeth: it saw many true occlusions, and the reversed order fails it.
  EXPECT_GT(total_pairs, 1000);
  std::printf("true occlusions checked: %ld, violations of the reversed order: %ld\n", total_pairs,
              reversed_violations);
  EXPECT_GT(reversed_violations, total_pairs / 2);
}

TEST(OcclusionOrder, PixelOrderPaintsNearerSampleLastOnEveryRay) { check_orders(false); }
TEST(OcclusionOrder, FacetOrderPaintsNearerFacetLastOnEveryRay) { check_orders(true); }

TEST(OcclusionOrder, EpipoleInsideGivesFourSheetsTowardIt) {
  // ew > 0 with the epipole at (10.3, 5.7) in a 20x12 image.
  const OcclusionOrder o = OcclusionOrder::for_pixels({10.3, 5.7, 1.0}, 20, 12);
  EXPECT_EQ(o.columns, (std::vector<IndexRun>{{0, 11, 1}, {19, 10, -1}}));
  EXPECT_EQ(o.rows, (std::vector<IndexRun>{{0, 6, 1}, {11, 5, -1}}));
  const OcclusionOrder f = OcclusionOrder::for_facets({10.3, 5.7, 1.0}, 20, 12);
  // Cells 0..18: cell 10 holds x* and is painted last.
  EXPECT_EQ(f.columns, (std::vector<IndexRun>{{0, 10, 1}, {18, 10, -1}, {10, 11, 1}}));
  EXPECT_EQ(f.rows, (std::vector<IndexRun>{{0, 5, 1}, {10, 5, -1}, {5, 6, 1}}));
}

TEST(OcclusionOrder, NegativeWPaintsAwayFromTheEpipoleSharedCellFirst) {
  const OcclusionOrder o = OcclusionOrder::for_pixels({-10.3, -5.7, -1.0}, 20, 12);
  EXPECT_EQ(o.columns, (std::vector<IndexRun>{{10, -1, -1}, {11, 20, 1}}));
  const OcclusionOrder f = OcclusionOrder::for_facets({-10.3, -5.7, -1.0}, 20, 12);
  EXPECT_EQ(f.columns, (std::vector<IndexRun>{{10, 11, 1}, {9, -1, -1}, {11, 19, 1}}));
}

TEST(OcclusionOrder, EpipoleOutsideOrOnTheBorderGivesOneRun) {
  EXPECT_EQ(OcclusionOrder::for_pixels({-5, 3, 1}, 20, 12).columns,
            (std::vector<IndexRun>{{19, -1, -1}}));
  EXPECT_EQ(OcclusionOrder::for_pixels({25, 3, 1}, 20, 12).columns,
            (std::vector<IndexRun>{{0, 20, 1}}));
  // On the last column: every pixel is at or left of x*.
  EXPECT_EQ(OcclusionOrder::for_pixels({19, 3, 1}, 20, 12).columns,
            (std::vector<IndexRun>{{0, 20, 1}}));
  EXPECT_EQ(OcclusionOrder::for_facets({19, 3, 1}, 20, 12).columns,
            (std::vector<IndexRun>{{0, 19, 1}}));
  // A vanishing w (epipole at infinity to the right) must not overflow.
  EXPECT_EQ(OcclusionOrder::for_pixels({1, 0, 1e-300}, 20, 12).columns,
            (std::vector<IndexRun>{{0, 20, 1}}));
}

TEST(OcclusionOrder, EpipoleAtInfinityPaintsTowardItsDirection) {
  const OcclusionOrder o = OcclusionOrder::for_pixels({-1, 2, 0}, 20, 12);
  EXPECT_EQ(o.columns, (std::vector<IndexRun>{{19, -1, -1}}));
  EXPECT_EQ(o.rows, (std::vector<IndexRun>{{0, 12, 1}}));
}

TEST(OcclusionOrder, NoTranslationVisitsEverySampleOnce) {
  const OcclusionOrder o = OcclusionOrder::for_pixels({0, 0, 0}, 7, 5);
  long count = 0;
  o.for_each([&](int, int) { ++count; });
  EXPECT_EQ(count, 35);
}

}  // namespace
}  // namespace stereocast
