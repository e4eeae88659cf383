#include "video_rd_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ssim.h"

namespace stereocast::eval {
namespace {

cv::Mat interior_of(const Image& image) {
  const cv::Mat whole(image.height(), image.width(), CV_8UC3,
                      const_cast<std::uint8_t*>(image.data()));
  const cv::Rect inner(kInteriorBorder, kInteriorBorder, image.width() - 2 * kInteriorBorder,
                       image.height() - 2 * kInteriorBorder);
  cv::Mat f;
  whole(inner).convertTo(f, CV_32F);
  return f;
}

// The cubic through `points` (x, log10 rate) by least squares, as coefficients c0..c3 of
// (x − centre); x is centred so that the normal equations stay well conditioned.
std::array<double, 4> fit_cubic(const std::vector<RatePoint>& points, double centre) {
  double m[4][5] = {};
  for (const RatePoint& p : points) {
    const double x = p.quality - centre, y = std::log10(p.rate);
    const double powers[4] = {1, x, x * x, x * x * x};
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) m[r][c] += powers[r] * powers[c];
      m[r][4] += powers[r] * y;
    }
  }
  for (int k = 0; k < 4; ++k) {  // Gauss-Jordan with partial pivoting
    int pivot = k;
    for (int r = k + 1; r < 4; ++r)
      if (std::abs(m[r][k]) > std::abs(m[pivot][k])) pivot = r;
    for (int c = 0; c < 5; ++c) std::swap(m[k][c], m[pivot][c]);
    for (int r = 0; r < 4; ++r) {
      if (r == k || m[k][k] == 0) continue;
      const double f = m[r][k] / m[k][k];
      for (int c = k; c < 5; ++c) m[r][c] -= f * m[k][c];
    }
  }
  std::array<double, 4> coef{};
  for (int k = 0; k < 4; ++k) coef[std::size_t(k)] = m[k][k] != 0 ? m[k][4] / m[k][k] : 0;
  return coef;
}

// ∫ of the cubic from a to b (in x − centre).
double integral(const std::array<double, 4>& c, double a, double b) {
  const auto primitive = [&](double x) {
    return x * (c[0] + x * (c[1] / 2 + x * (c[2] / 3 + x * c[3] / 4)));
  };
  return primitive(b) - primitive(a);
}

}  // namespace

ViewQuality interior_quality(const Image& test, const Image& truth, bool with_ssim) {
  const cv::Mat a = interior_of(test), b = interior_of(truth);
  const double mse = cv::norm(a, b, cv::NORM_L2SQR) / double(a.total() * 3);
  ViewQuality q;
  q.psnr = mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : 99.0;
  if (with_ssim) q.ssim = mean_of_channels(ssim_map(a, b));
  return q;
}

void DeltaError::add(const DeltaMap& decoded, const DeltaMap& input, double px_per_delta) {
  for (std::size_t i = 0; i < input.size(); ++i) {
    const float in = input.data()[i], out = decoded.data()[i];
    if (std::isnan(in)) continue;
    if (std::isnan(out)) {
      ++lost;
      continue;
    }
    const double e = std::abs(double(out) - double(in)) * px_per_delta;
    sum_px += e;
    max_px = std::max(max_px, e);
    ++samples;
  }
}

std::optional<double> bd_rate(std::vector<RatePoint> anchor, std::vector<RatePoint> test) {
  if (anchor.size() < 4 || test.size() < 4) return std::nullopt;
  const auto range = [](const std::vector<RatePoint>& v) {
    const auto [lo, hi] = std::minmax_element(
        v.begin(), v.end(),
        [](const RatePoint& a, const RatePoint& b) { return a.quality < b.quality; });
    return std::pair{lo->quality, hi->quality};
  };
  const auto [a_lo, a_hi] = range(anchor);
  const auto [t_lo, t_hi] = range(test);
  const double lo = std::max(a_lo, t_lo), hi = std::min(a_hi, t_hi);
  if (!(hi > lo)) return std::nullopt;
  const double centre = (lo + hi) / 2;
  const std::array<double, 4> fa = fit_cubic(anchor, centre), ft = fit_cubic(test, centre);
  const double mean_diff =
      (integral(ft, lo - centre, hi - centre) - integral(fa, lo - centre, hi - centre)) / (hi - lo);
  return (std::pow(10.0, mean_diff) - 1) * 100;
}

std::optional<double> quality_at_rate(std::vector<RatePoint> curve, double rate) {
  std::sort(curve.begin(), curve.end(),
            [](const RatePoint& a, const RatePoint& b) { return a.rate < b.rate; });
  for (std::size_t i = 1; i < curve.size(); ++i) {
    const RatePoint &a = curve[i - 1], &b = curve[i];
    if (rate < a.rate || rate > b.rate || b.rate <= a.rate) continue;
    const double t = std::log(rate / a.rate) / std::log(b.rate / a.rate);
    return a.quality + t * (b.quality - a.quality);
  }
  return std::nullopt;
}

}  // namespace stereocast::eval
