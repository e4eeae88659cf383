#include "dense_disparity.h"

#include <algorithm>
#include <cmath>

#include "band_refinement.h"
#include "census_cost.h"
#include "disparity_selection.h"
#include "edge_aware_smoothing.h"
#include "photo_consistency_repair.h"
#include "stereocast/encoder.h"

namespace stereocast::encoder_internal {

Image half_size(const Image& image) {
  const int w = (image.width() + 1) / 2, h = (image.height() + 1) / 2;
  Image half(w, h, 3);
  for (int y = 0; y < h; ++y) {
    const int y0 = 2 * y, y1 = std::min(2 * y + 1, image.height() - 1);
    for (int x = 0; x < w; ++x) {
      const int x0 = 2 * x, x1 = std::min(2 * x + 1, image.width() - 1);
      for (int c = 0; c < 3; ++c) {
        const int sum =
            image.at(x0, y0, c) + image.at(x1, y0, c) + image.at(x0, y1, c) + image.at(x1, y1, c);
        half.at(x, y, c) = static_cast<std::uint8_t>((sum + 2) / 4);
      }
    }
  }
  return half;
}

namespace {

// Inconsistent pixels: filled from the background side, then given the weighted median of
// their trusted neighbours. Returns the number of pixels that were inconsistent.
long fill_inconsistent(DisparityMap& disparity, const Image& guide, int radius, int threads) {
  Mask inconsistent(disparity.width(), disparity.height());
  long count = 0;
  for (std::size_t i = 0; i < disparity.size(); ++i)
    if (std::isnan(disparity.data()[i])) inconsistent.data()[i] = 1, ++count;
  if (count == 0) return 0;
  if (!fill_unknown_from_background(disparity)) {
    disparity.fill(0.0f);  // nothing consistent at all: no evidence of any depth
    return count;
  }
  WeightedMedianParameters median;
  median.radius = radius;
  weighted_median_at(disparity, inconsistent, guide, median, threads);
  return count;
}

// `refined`: the maps come from a coarser level, whose holes were filled already, so the
// remaining ones are small and a small median window suffices (its cost grows with r²).
long finish_pair(PairDisparities& pair, const Image& left, const Image& right, bool refined,
                 const DenseParameters& parameters) {
  left_right_check(pair, parameters.agreement.consistency_px);
  const int radius = refined ? 3 : WeightedMedianParameters{}.radius;
  return fill_inconsistent(pair.left, left, radius, parameters.threads) +
         fill_inconsistent(pair.right, right, radius, parameters.threads);
}

PairDisparities match_full_resolution(const Image& left, const Image& right, DisparityRange range,
                                      const DenseParameters& parameters) {
  const GreyImage left_grey = to_grey(left), right_grey = to_grey(right);
  const CensusImage left_census = census_transform(left_grey, parameters.threads);
  const CensusImage right_census = census_transform(right_grey, parameters.threads);
  const CostVolume volume =
      census_cost_volume(left_census, right_census, range, parameters.threads);
  const AggregatedCost aggregated =
      aggregate_sgm(volume, left_grey, parameters.sgm, parameters.threads);
  return select_disparities(aggregated, parameters.threads);
}

PairDisparities refine_from_coarse(const Image& left, const Image& right,
                                   const PairDisparities& coarse,
                                   const DenseParameters& parameters) {
  const int w = left.width(), h = left.height();
  const CensusImage left_census = census_transform(to_grey(left), parameters.threads);
  const CensusImage right_census = census_transform(to_grey(right), parameters.threads);
  PairDisparities fine;
  fine.left =
      refine_in_band(left_census, right_census, upsample_twice(coarse.left, w, h), kLeftSign,
                     parameters.refinement_band, parameters.refinement_window, parameters.threads);
  fine.right =
      refine_in_band(right_census, left_census, upsample_twice(coarse.right, w, h), kRightSign,
                     parameters.refinement_band, parameters.refinement_window, parameters.threads);
  return fine;
}

// Stage 3: every disparity of both views replaced by its joint bilateral mean on the colour
// image, among the window's disparities within smoothing_within px of its own.
void smooth(PairDisparities& pair, const Image& left, const Image& right,
            const DenseParameters& parameters) {
  WeightedMedianParameters weights;
  weights.radius = parameters.smoothing_radius;
  weights.colour_sigma = parameters.smoothing_colour_sigma;
  weights.spatial_sigma = parameters.smoothing_spatial_sigma;
  Mask all(left.width(), left.height());
  all.fill(1);
  bilateral_mean_refine(pair.left, all, left, weights, parameters.smoothing_within,
                        parameters.threads);
  bilateral_mean_refine(pair.right, all, right, weights, parameters.smoothing_within,
                        parameters.threads);
}

}  // namespace

PairDisparities dense_disparities(const Image& left, const Image& right, DisparityRange range,
                                  const DenseParameters& parameters, DenseStatistics* statistics) {
  // The stages in order; each works on the pair the one before left (both views, since every
  // test of a view's disparity looks at the other view's: stereo_side.h).
  //  1. Matching: census SGM over the whole range where the cost volume fits max_volume,
  //     else this function at half size first and a band search around its upsampled result.
  //     Needs the images; leaves NaN where no disparity won.
  //  2. Finishing: the left-right check (agreement.consistency_px) invalidates what the
  //     views do not confirm; those pixels are filled from the background side, then given
  //     the weighted median of their trusted neighbours. Needs 1 for both views; leaves every
  //     pixel a disparity.
  //  3. Smoothing: a joint bilateral mean on the colour image, within smoothing_within px.
  //  4. Photometric repair: the pixels whose colour disagrees with their match
  //     (agreement.colour_mismatch) are matched again with adaptive support weights, kept
  //     where the other view confirms them. Needs 3's sub-pixel disparities of both views.
  //  5. Segment planes: per colour segment, its unreliable pixels (StereoSide::reliable on 4's
  //     result) or those off its plane take the plane that explains them best.
  // 4 and 5 run only at the level matched over the whole range (1's first branch): there
  // max_volume bounds their search; a finer level inherits them through its band search.
  const double volume = double(left.width()) * left.height() * range.count();
  const bool coarse_first =
      volume > parameters.max_volume && left.width() >= 64 && left.height() >= 64;
  PairDisparities pair;
  if (coarse_first) {
    const DisparityRange half_range{static_cast<int>(std::floor(range.min / 2.0)) - 1,
                                    static_cast<int>(std::ceil(range.max / 2.0)) + 1};
    const PairDisparities coarse =
        dense_disparities(half_size(left), half_size(right), half_range, parameters, statistics);
    pair = refine_from_coarse(left, right, coarse, parameters);
  } else {
    pair = match_full_resolution(left, right, range, parameters);
  }
  const long inconsistent = finish_pair(pair, left, right, coarse_first, parameters);
  if (parameters.smoothing_radius > 0) smooth(pair, left, right, parameters);
  if (parameters.repair_mismatching && !coarse_first) {
    PhotoConsistencyRepairParameters repair = parameters.repair;
    repair.threads = parameters.threads;
    repair.agreement = parameters.agreement;
    repair_photo_inconsistent(pair, left, right, range, repair);
  }
  if (parameters.repair_segments && !coarse_first) {
    SegmentPlaneRepairParameters segments = parameters.segments;
    segments.threads = parameters.threads;
    segments.agreement = parameters.agreement;
    repair_segment_planes(pair, left, right, range, segments);
  }
  if (statistics) {
    if (coarse_first)
      ++statistics->levels;
    else
      statistics->levels = 1;
    statistics->inconsistent_fraction = double(inconsistent) / (2.0 * double(left.size() / 3));
  }
  return pair;
}

}  // namespace stereocast::encoder_internal
