// Feature detection, description and mutual ratio-tested FLANN matching.
#include <algorithm>
#include <cstdlib>
#include <exception>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>
#include <tuple>

#include "census_cost.h"
#include "sparse_matching.h"

namespace stereocast::encoder_internal {

namespace {

constexpr float kRatio = 0.8f;
constexpr int kMaxKeypoints = 5000;

cv::Ptr<cv::Feature2D> make_detector(FeatureKind kind) {
  switch (kind) {
    case FeatureKind::kOrb:
      return cv::ORB::create(kMaxKeypoints);
    case FeatureKind::kAkaze:
      return cv::AKAZE::create();
    case FeatureKind::kSift:
      break;
  }
  return cv::SIFT::create(0, 3, 0.02);
}

// Sorted by strength, then position: a canonical order whatever order the detector's
// threads produced; the strongest kMaxKeypoints are kept.
void canonical_order(std::vector<cv::KeyPoint>& keypoints) {
  const auto key = [](const cv::KeyPoint& k) {
    return std::make_tuple(-k.response, k.pt.y, k.pt.x, k.size, k.angle, k.octave);
  };
  std::sort(keypoints.begin(), keypoints.end(),
            [&](const cv::KeyPoint& a, const cv::KeyPoint& b) { return key(a) < key(b); });
  if (keypoints.size() > kMaxKeypoints) keypoints.resize(kMaxKeypoints);
}

struct Described {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

Described describe(const Image& image, cv::Feature2D& detector, double scale) {
  const GreyImage grey = to_grey(image);
  cv::Mat full(grey.height(), grey.width(), CV_8UC1, const_cast<std::uint8_t*>(grey.data()));
  cv::Mat scaled;
  if (scale < 1.0)
    cv::resize(full, scaled, cv::Size(), scale, scale, cv::INTER_AREA);
  else
    scaled = full;
  Described d;
  detector.detect(scaled, d.keypoints);
  canonical_order(d.keypoints);
  detector.compute(scaled, d.keypoints, d.descriptors);
  return d;
}

cv::Ptr<cv::DescriptorMatcher> make_matcher(const cv::Mat& descriptors) {
  if (descriptors.type() == CV_32F)
    return cv::makePtr<cv::FlannBasedMatcher>(cv::makePtr<cv::flann::KDTreeIndexParams>(4),
                                              cv::makePtr<cv::flann::SearchParams>(64));
  return cv::makePtr<cv::FlannBasedMatcher>(cv::makePtr<cv::flann::LshIndexParams>(6, 12, 1),
                                            cv::makePtr<cv::flann::SearchParams>(64));
}

// For each query row, the index of its ratio-tested nearest train row, or −1.
std::vector<int> ratio_matches(const cv::Mat& query, const cv::Mat& train) {
  std::vector<int> best(query.rows, -1);
  if (query.empty() || train.rows < 2) return best;
  // FLANN's randomised trees draw from this thread's cv::theRNG (std::rand in older
  // versions): fixed seeds make them reproducible.
  cv::theRNG().state = 0x5eed;
  std::srand(0x5eed);
  std::vector<std::vector<cv::DMatch>> knn;
  make_matcher(train)->knnMatch(query, train, knn, 2);
  for (const auto& candidates : knn) {
    if (candidates.size() < 2) continue;
    if (candidates[0].distance < kRatio * candidates[1].distance)
      best[candidates[0].queryIdx] = candidates[0].trainIdx;
  }
  return best;
}

}  // namespace

Result<FeatureMatches> match_features(const Image& left, const Image& right, FeatureKind kind,
                                      int max_side, int threads) {
  try {
    // OpenCV's own threads make SIFT's keypoint set depend on scheduling (duplicates are
    // removed after a partial sort), so each image is described single-threaded and the two
    // images run concurrently instead.
    cv::setNumThreads(1);
    const double scale = std::min(1.0, double(max_side) / std::max(left.width(), left.height()));
    Described l, r;
    std::exception_ptr failure;
    std::thread right_worker;
    if (threads >= 2)
      right_worker = std::thread([&] {
        try {
          r = describe(right, *make_detector(kind), scale);
        } catch (...) {
          failure = std::current_exception();
        }
      });
    l = describe(left, *make_detector(kind), scale);
    if (right_worker.joinable())
      right_worker.join();
    else
      r = describe(right, *make_detector(kind), scale);
    if (failure) std::rethrow_exception(failure);
    FeatureMatches result;
    result.keypoints_left = static_cast<int>(l.keypoints.size());
    result.keypoints_right = static_cast<int>(r.keypoints.size());
    const std::vector<int> forward = ratio_matches(l.descriptors, r.descriptors);
    const std::vector<int> backward = ratio_matches(r.descriptors, l.descriptors);
    const auto to_full = [scale](float v) { return static_cast<float>((v + 0.5) / scale - 0.5); };
    for (std::size_t i = 0; i < forward.size(); ++i) {
      const int j = forward[i];
      if (j < 0 || backward[j] != static_cast<int>(i)) continue;
      const cv::Point2f a = l.keypoints[i].pt, b = r.keypoints[j].pt;
      result.pairs.push_back({to_full(a.x), to_full(a.y), to_full(b.x), to_full(b.y)});
    }
    return result;
  } catch (const std::exception& e) {  // cv::Exception, and std::length_error from SIFT
    return Status(ErrorCode::kInvalidArgument, std::string("feature matching failed: ") + e.what());
  }
}

}  // namespace stereocast::encoder_internal
