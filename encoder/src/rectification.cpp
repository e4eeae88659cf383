// Rectifying homographies (calibrated and not), resampling, and δ back in the original views.
#include "rectification.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "stereocast/encoder.h"

namespace stereocast::encoder_internal {

namespace {

Mat3 from_cv(const cv::Mat& m) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m.at<double>(i, j);
  return r;
}

// (x, y) of the homogeneous point H·(x, y, 1); false when it maps to infinity or behind.
bool apply(const Mat3& H, double x, double y, double& out_x, double& out_y) {
  const Vec3 p = H * Vec3{x, y, 1.0};
  if (!(p.z > 0)) return false;
  out_x = p.x / p.z;
  out_y = p.y / p.z;
  return true;
}

// Shifts both rectified fields by one translation (rows stay aligned, disparities change by
// nothing) so that the union of the two images' rectified corners starts at (0, 0), and sets
// the rectified size to that union, capped at twice the original size (centred).
void fit_field(PairRectification& r, int w, int h) {
  double low_x = 1e300, low_y = 1e300, high_x = -1e300, high_y = -1e300;
  for (const Mat3* H : {&r.to_rectified_first, &r.to_rectified_second})
    for (const double cx : {-0.5, w - 0.5})
      for (const double cy : {-0.5, h - 0.5}) {
        double x, y;
        if (!apply(*H, cx, cy, x, y)) continue;
        low_x = std::min(low_x, x), high_x = std::max(high_x, x);
        low_y = std::min(low_y, y), high_y = std::max(high_y, y);
      }
  if (!(low_x <= high_x)) low_x = high_x = low_y = high_y = 0;
  const double span_x = std::min(high_x - low_x, 2.0 * w);
  const double span_y = std::min(high_y - low_y, 2.0 * h);
  r.width = std::max(w, static_cast<int>(std::ceil(span_x)));
  r.height = std::max(h, static_cast<int>(std::ceil(span_y)));
  // Centre the union in the field (pixel centres at integers, so the edge is at −0.5).
  const double shift_x = (r.width - 1) / 2.0 - (low_x + high_x) / 2.0;
  const double shift_y = (r.height - 1) / 2.0 - (low_y + high_y) / 2.0;
  Mat3 T = Mat3::identity();
  T(0, 2) = shift_x;
  T(1, 2) = shift_y;
  r.to_rectified_first = T * r.to_rectified_first;
  r.to_rectified_second = T * r.to_rectified_second;
}

}  // namespace

bool second_is_right_of(const View& first, const View& second) {
  const Vec3 x_axis = normalized(first.U()) + normalized(second.U());
  return dot(second.C() - first.C(), x_axis) > 0;
}

Result<PairRectification> rectify_calibrated(const View& first, const View& second) {
  const int w = first.width(), h = first.height();
  const Vec3 offset = second.C() - first.C();
  const double baseline = norm(offset);
  if (!(baseline > 0) || w != second.width() || h != second.height())
    return Status(ErrorCode::kInvalidArgument,
                  "the rig's cameras cannot be rectified: their centres coincide or their "
                  "image sizes differ");
  const Vec3 x = offset / baseline;
  const Vec3 axis = normalized(first.optical_axis() + second.optical_axis());
  // Beyond 45° the epipoles come close to the images and a rectified view covers little.
  if (std::abs(dot(x, first.optical_axis())) > std::sqrt(0.5) ||
      std::abs(dot(x, second.optical_axis())) > std::sqrt(0.5))
    return Status(ErrorCode::kInvalidArgument,
                  "the rig's cameras cannot be rectified: the baseline runs within 45° of an "
                  "optical axis");
  const Vec3 y = normalized(cross(axis, x));
  const Vec3 z = cross(x, y);
  const Mat3 R = Mat3::from_rows(x, y, z);
  // For P = Rᵀ·K⁻¹ without skew, |U| = 1/fx and |V| = 1/fy.
  const double f = 0.25 * (1 / norm(first.U()) + 1 / norm(second.U()) + 1 / norm(first.V()) +
                           1 / norm(second.V()));
  // The principal point is set by fit_field.
  Mat3 K = Mat3::identity();
  K(0, 0) = K(1, 1) = f;
  STEREOCAST_ASSIGN_OR_RETURN(View a, View::from_krc(K, R, first.C(), w, h));
  STEREOCAST_ASSIGN_OR_RETURN(View b, View::from_krc(K, R, second.C(), w, h));
  // A pixel and its rectified position see along one ray: P_rect·x_rect ∝ P·x.
  PairRectification r{a.P_inverse() * first.P(),
                      b.P_inverse() * second.P(),
                      std::move(a),
                      std::move(b),
                      baseline,
                      true,
                      0,
                      0};
  const Mat3 unshifted = r.to_rectified_first;
  fit_field(r, w, h);
  // The rectified views follow the shift: P_rect·T⁻¹ (same U and V, so still δ = 1/Z).
  const Mat3 undo = unshifted * inverse(r.to_rectified_first).value_or(Mat3::identity());
  STEREOCAST_ASSIGN_OR_RETURN(r.first,
                              View::from_p(first.C(), r.first.P() * undo, r.width, r.height));
  STEREOCAST_ASSIGN_OR_RETURN(r.second,
                              View::from_p(second.C(), r.second.P() * undo, r.width, r.height));
  return r;
}

Result<PairRectification> rectify_uncalibrated(const std::vector<PointPair>& inliers,
                                               const View& first, const View& second) {
  std::vector<cv::Point2f> left, right;
  for (const PointPair& p : inliers) {
    left.emplace_back(p.left_x, p.left_y);
    right.emplace_back(p.right_x, p.right_y);
  }
  const Status failed(ErrorCode::kInvalidArgument,
                      "the pair is not rectified and no rectifying homographies were found");
  if (left.size() < 8) return failed;
  cv::Mat H1, H2;
  try {
    // The inliers already passed RANSAC: the linear fit on all of them is the least-squares F.
    const cv::Mat F = cv::findFundamentalMat(left, right, cv::FM_8POINT);
    if (F.rows != 3 || F.cols != 3) return failed;
    if (!cv::stereoRectifyUncalibrated(left, right, F, cv::Size(first.width(), first.height()), H1,
                                       H2, 3.0))
      return failed;
  } catch (const cv::Exception&) {
    return failed;
  }
  // OpenCV may return homographies of either sign; a positive last row keeps x̄·w > 0.
  Mat3 a = from_cv(H1), b = from_cv(H2);
  const double cx = (first.width() - 1) / 2.0, cy = (first.height() - 1) / 2.0;
  if ((a * Vec3{cx, cy, 1}).z < 0) a = a * -1.0;
  if ((b * Vec3{cx, cy, 1}).z < 0) b = b * -1.0;
  PairRectification r{a, b, first, second, norm(second.C() - first.C()), false, 0, 0};
  fit_field(r, first.width(), first.height());
  return r;
}

std::vector<PointPair> to_rectified(const std::vector<PointPair>& pairs,
                                    const PairRectification& rectification) {
  std::vector<PointPair> out;
  out.reserve(pairs.size());
  for (const PointPair& p : pairs) {
    double lx = -1e9, ly = -1e9, rx = 1e9, ry = 1e9;  // unmappable: far from row-aligned
    apply(rectification.to_rectified_first, p.left_x, p.left_y, lx, ly);
    apply(rectification.to_rectified_second, p.right_x, p.right_y, rx, ry);
    out.push_back({float(lx), float(ly), float(rx), float(ry)});
  }
  return out;
}

Image resample_rectified(const Image& image, const Mat3& to_rectified, int w, int h) {
  const Mat3 to_original = inverse(to_rectified).value_or(Mat3::identity());
  cv::Mat map_x(h, w, CV_32FC1), map_y(h, w, CV_32FC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double ox = -1, oy = -1;  // behind the camera: outside the source
      apply(to_original, x, y, ox, oy);
      map_x.at<float>(y, x) = static_cast<float>(ox);
      map_y.at<float>(y, x) = static_cast<float>(oy);
    }
  Image out(w, h, 3);
  const cv::Mat source(image.height(), image.width(), CV_8UC3,
                       const_cast<std::uint8_t*>(image.data()));
  cv::Mat target(h, w, CV_8UC3, out.data());
  cv::remap(source, target, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

DeltaMap delta_for_original(const View& original, const Mat3& to_rectified, const View& rectified,
                            const DeltaMap& rectified_delta, bool calibrated) {
  const int w = original.width(), h = original.height();
  DeltaMap delta(w, h, 1, kUnknownDelta);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double rx, ry;
      if (!apply(to_rectified, x, y, rx, ry)) continue;
      const long ix = std::lround(rx), iy = std::lround(ry);
      if (ix < 0 || iy < 0 || ix >= rectified_delta.width() || iy >= rectified_delta.height())
        continue;
      const float d = rectified_delta.at(int(ix), int(iy));
      if (!(d > 0) || !calibrated) {
        delta.at(x, y) = std::isnan(d) ? kUnknownDelta : std::max(0.0f, d);
        continue;
      }
      // The exact rectified position, not the sample's: the same ray as the pixel's.
      const View::Projection p = original.project(rectified.point_at(rx, ry, d));
      delta.at(x, y) = p.in_front ? static_cast<float>(p.delta) : 0.0f;
    }
  fill_unknown_from_background(delta);
  return delta;
}

}  // namespace stereocast::encoder_internal
