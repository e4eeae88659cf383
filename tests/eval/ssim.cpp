#include "ssim.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace stereocast::eval {

cv::Mat ssim_map(const cv::Mat& a, const cv::Mat& b) {
  // Scalar::all: a bare double added to a multi-channel Mat reaches only its first channel.
  const cv::Scalar c1 = cv::Scalar::all(std::pow(0.01 * 255, 2));
  const cv::Scalar c2 = cv::Scalar::all(std::pow(0.03 * 255, 2));
  const auto blur = [](const cv::Mat& m) {
    cv::Mat r;
    cv::GaussianBlur(m, r, cv::Size(11, 11), 1.5);
    return r;
  };
  const cv::Mat mu_a = blur(a), mu_b = blur(b);
  const cv::Mat aa = blur(a.mul(a)) - mu_a.mul(mu_a), bb = blur(b.mul(b)) - mu_b.mul(mu_b);
  const cv::Mat ab = blur(a.mul(b)) - mu_a.mul(mu_b);
  const cv::Mat num = (2 * mu_a.mul(mu_b) + c1).mul(2 * ab + c2);
  const cv::Mat den = (mu_a.mul(mu_a) + mu_b.mul(mu_b) + c1).mul(aa + bb + c2);
  cv::Mat map;
  cv::divide(num, den, map);
  return map;
}

double mean_of_channels(const cv::Mat& map) {
  const cv::Scalar m = cv::mean(map);
  double sum = 0;
  for (int c = 0; c < map.channels() && c < 3; ++c) sum += m[c];
  return sum / std::min(map.channels(), 3);
}

}  // namespace stereocast::eval
