// Structural similarity, one definition for the evaluations.
#pragma once

#include <opencv2/core.hpp>

namespace stereocast::eval {

// The SSIM map of two images of one size and type (float or double, any channel count):
// Wang et al. 2004, an 11x11 Gaussian window with σ = 1.5, K1 = 0.01, K2 = 0.03, 8-bit peak.
cv::Mat ssim_map(const cv::Mat& a, const cv::Mat& b);

// The mean of a map's values over its (up to three) channels.
double mean_of_channels(const cv::Mat& map);

}  // namespace stereocast::eval
