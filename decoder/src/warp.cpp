#include "stereocast/warp.h"

#include <utility>

#include "warp_kernels.h"

namespace stereocast {

Result<Reference> Reference::create(View view, Image colour, DeltaMap delta) {
  const auto size_text = [](int w, int h) { return std::to_string(w) + "x" + std::to_string(h); };
  if (colour.channels() != 3)
    return Status(ErrorCode::kInvalidArgument, "reference colour must be 3-channel RGB, got " +
                                                   std::to_string(colour.channels()));
  if (delta.channels() != 1)
    return Status(ErrorCode::kInvalidArgument, "reference delta map must have one channel");
  if (colour.width() != view.width() || colour.height() != view.height())
    return Status(ErrorCode::kSizeMismatch,
                  "reference colour is " + size_text(colour.width(), colour.height()) +
                      " but its view is " + size_text(view.width(), view.height()));
  if (delta.width() != view.width() || delta.height() != view.height())
    return Status(ErrorCode::kSizeMismatch,
                  "reference delta map is " + size_text(delta.width(), delta.height()) +
                      " but its view is " + size_text(view.width(), view.height()));
  return Reference(std::move(view), std::move(colour), std::move(delta));
}

Status Reference::set_occlusion_layer(Image colour, DeltaMap delta) {
  Result<Reference> layer = create(view_, std::move(colour), std::move(delta));
  if (!layer.ok())
    return Status(layer.status().code(), "occlusion layer: " + layer.status().message());
  occlusion_ = std::make_shared<const Reference>(std::move(*layer));
  return {};
}

Reference::Planes Reference::release() && {
  occlusion_.reset();
  return {std::move(colour_), std::move(delta_)};
}

std::optional<Reconstruction> parse_reconstruction(std::string_view name) {
  if (name == "points") return Reconstruction::kPoints;
  if (name == "splats") return Reconstruction::kSplats;
  if (name == "facets") return Reconstruction::kFacets;
  return std::nullopt;
}

WarpPlan WarpPlan::create(const View& reference, const View& desired) {
  WarpPlan plan;
  if (desired.C() == reference.C() && desired.P() == reference.P()) {
    // The identity warp, exactly: P'⁻¹·P computed in floating point is only close to I.
    plan.A = Mat3::identity();
    return plan;
  }
  plan.A = desired.P_inverse() * reference.P();
  plan.e = desired.P_inverse() * (reference.C() - desired.C());
  plan.epipole = reference.P_inverse() * (desired.C() - reference.C());
  return plan;
}

void WarpedImage::reset(int width, int height) {
  if (colour.width() != width || colour.height() != height) {
    colour = Image(width, height, 3);
    delta = DeltaMap(width, height);
    holes = Mask(width, height);
  }
  colour.fill(0);
  delta.fill(kUnknownDelta);
  holes.fill(1);
}

double WarpedImage::hole_fraction() const {
  if (holes.empty()) return 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < holes.size(); ++i) count += holes.data()[i];
  return static_cast<double>(count) / static_cast<double>(holes.size());
}

namespace detail {

const WarpKernels& plain_warp_kernels() {
  static const WarpKernels kernels{
      "plain", plain::paint_points,  plain::paint_splats, plain::paint_facets, nullptr,
      nullptr, plain::fetch_backward};
  return kernels;
}

const WarpKernels& fast_warp_kernels() {
  static const WarpKernels kernels{"fast",
                                   fast::paint_points,
                                   fast::paint_splats,
                                   fast::paint_facets,
                                   fast::paint_points_into_holes,
                                   fast::paint_splats_into_holes,
                                   fast::fetch_backward};
  return kernels;
}

const WarpKernels& active_warp_kernels() {
#if defined(STEREOCAST_FAST_PATHS) && STEREOCAST_FAST_PATHS
  return fast_warp_kernels();
#else
  return plain_warp_kernels();
#endif
}

void warp_with(const WarpKernels& kernels, const Reference& reference, const View& desired,
               const WarpOptions& options, WarpedImage& out) {
  out.reset(desired.width(), desired.height());
  const WarpPlan plan = WarpPlan::create(reference.view(), desired);
  const int w = reference.view().width(), h = reference.view().height();
  switch (options.reconstruction) {
    case Reconstruction::kPoints:
      kernels.points(reference, plan, OcclusionOrder::for_pixels(plan.epipole, w, h), out);
      break;
    case Reconstruction::kSplats:
      kernels.splats(reference, plan, OcclusionOrder::for_pixels(plan.epipole, w, h), options, out);
      break;
    case Reconstruction::kFacets:
      kernels.facets(reference, plan, OcclusionOrder::for_facets(plan.epipole, w, h), options, out);
      break;
  }
}

void warp_into_holes_with(const WarpKernels& kernels, const Reference& reference,
                          const View& desired, const WarpOptions& options, WarpedImage& out) {
  if (out.colour.width() != desired.width() || out.colour.height() != desired.height()) {
    out.reset(desired.width(), desired.height());
  }
  const WarpPlan plan = WarpPlan::create(reference.view(), desired);
  const int w = reference.view().width(), h = reference.view().height();
  if (options.reconstruction == Reconstruction::kPoints && kernels.points_into_holes) {
    kernels.points_into_holes(reference, plan, OcclusionOrder::for_pixels(plan.epipole, w, h), out);
    return;
  }
  if (options.reconstruction == Reconstruction::kSplats && kernels.splats_into_holes) {
    kernels.splats_into_holes(reference, plan, OcclusionOrder::for_pixels(plan.epipole, w, h),
                              options, out);
    return;
  }
  // The definition: the whole warp, copied into the holes it covers.
  thread_local WarpedImage whole;
  warp_with(kernels, reference, desired, options, whole);
  for (int y = 0; y < desired.height(); ++y) {
    std::uint8_t* holes = out.holes.row(y);
    const std::uint8_t* covered_there = whole.holes.row(y);
    for (int x = 0; x < desired.width(); ++x) {
      if (!holes[x] || covered_there[x]) continue;
      for (int c = 0; c < 3; ++c) out.colour.at(x, y, c) = whole.colour.at(x, y, c);
      out.delta.at(x, y) = whole.delta.at(x, y);
      holes[x] = 0;
    }
  }
}

}  // namespace detail

void warp_into_holes(const Reference& reference, const View& desired, const WarpOptions& options,
                     WarpedImage& out) {
  detail::warp_into_holes_with(detail::active_warp_kernels(), reference, desired, options, out);
}

void warp_into(const Reference& reference, const View& desired, const WarpOptions& options,
               WarpedImage& out) {
  detail::warp_with(detail::active_warp_kernels(), reference, desired, options, out);
}

WarpedImage warp(const Reference& reference, const View& desired, const WarpOptions& options) {
  WarpedImage out;
  warp_into(reference, desired, options, out);
  return out;
}

}  // namespace stereocast
