#include "undistortion.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace stereocast {

Result<Undistorter> Undistorter::make(const RigCamera& camera) {
  Undistorter u(camera);
  u.camera_.distortion.reset();
  if (!camera.distortion) return u;
  // rig_file.cpp reads a distortion only with K and checks it against the image (check_lens).
  if (!camera.K)
    return Status(ErrorCode::kInvalidArgument,
                  "camera '" + camera.name + "' has a lens model but no K to apply it with");
  STEREOCAST_RETURN_IF_ERROR(
      check_lens(*camera.distortion, *camera.K, camera.view.width(), camera.view.height()));
  u.lens_ = camera.distortion;
  u.K_ = *camera.K;
  const std::optional<Mat3> K_inverse = inverse(u.K_);
  if (!K_inverse)
    return Status(ErrorCode::kSingularCamera, "camera '" + camera.name + "': K is singular");
  u.K_inverse_ = *K_inverse;
  const int w = camera.view.width(), h = camera.view.height();
  u.map_x_.resize(std::size_t(w) * std::size_t(h));
  u.map_y_.resize(u.map_x_.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double dx, dy;
      u.distorted_pixel(x, y, dx, dy);
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      u.map_x_[i] = static_cast<float>(dx);
      u.map_y_[i] = static_cast<float>(dy);
    }
  return u;
}

void Undistorter::distorted_pixel(double x, double y, double& out_x, double& out_y) const {
  if (!lens_) {
    out_x = x, out_y = y;
    return;
  }
  const Vec3 n = K_inverse_ * Vec3{x, y, 1};
  double xd, yd;
  lens_->distort(n.x / n.z, n.y / n.z, xd, yd);
  const Vec3 p = K_ * Vec3{xd, yd, 1};
  out_x = p.x / p.z, out_y = p.y / p.z;
}

Result<ViewInput> Undistorter::apply(const ViewInput& input) const {
  const int w = camera_.view.width(), h = camera_.view.height();
  if (input.texture.width() != w || input.texture.height() != h || input.texture.channels() != 3)
    return Status(ErrorCode::kSizeMismatch, "the image of camera '" + camera_.name +
                                                "' is not its " + std::to_string(w) + "x" +
                                                std::to_string(h) + " RGB size");
  if (!lens_) return input;
  ViewInput out{camera_, Image(w, h, 3), std::nullopt};
  try {
    const cv::Mat map_x(h, w, CV_32FC1, const_cast<float*>(map_x_.data()));
    const cv::Mat map_y(h, w, CV_32FC1, const_cast<float*>(map_y_.data()));
    const cv::Mat source(h, w, CV_8UC3, const_cast<std::uint8_t*>(input.texture.data()));
    cv::Mat target(h, w, CV_8UC3, out.texture.data());
    cv::remap(source, target, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    if (input.known_delta) {
      if (!input.known_delta->same_size(input.texture))
        return Status(ErrorCode::kSizeMismatch,
                      "the δ map of camera '" + camera_.name + "' is not its image's size");
      // Nearest, so that depth edges stay edges; outside the lens's image δ is unknown.
      DeltaMap delta(w, h, 1);
      const cv::Mat from(h, w, CV_32FC1, const_cast<float*>(input.known_delta->data()));
      cv::Mat to(h, w, CV_32FC1, delta.data());
      cv::remap(from, to, map_x, map_y, cv::INTER_NEAREST, cv::BORDER_CONSTANT,
                cv::Scalar(double(kUnknownDelta)));
      out.known_delta = std::move(delta);
    }
  } catch (const cv::Exception& e) {
    return Status(ErrorCode::kUnsupportedInput,
                  "undistorting camera '" + camera_.name + "' failed: " + e.what());
  }
  return out;
}

}  // namespace stereocast
