// Rate–distortion curves as a small SVG (no plotting library is assumed on the machines that
// run the evaluation): one panel per source, rate on a log axis, one polyline per coding.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "video_rd_metrics.h"

namespace stereocast::eval {

struct PlotSeries {
  std::string name;
  std::string colour;  // an SVG colour
  std::vector<RatePoint> points;
};

struct PlotPanel {
  std::string title;
  std::vector<PlotSeries> series;
};

// One measured stream: its coding family ("video", "all-intra", "jpeg", "lossless"; others
// are not plotted) and its point.
struct PlotRow {
  std::string family;
  RatePoint point;
};
// The panel of one source: a curve per family, in the colours of docs/video_rd.md.
PlotPanel coding_panel(const std::string& title, const std::vector<PlotRow>& rows);

// The panels of a CSV that stereocast-eval-video-rd wrote (--csv), one per source in order,
// so that a figure can be redrawn without measuring again; nothing when it does not read.
std::optional<std::vector<PlotPanel>> panels_from_csv(const std::string& path);

// False when the file cannot be written.
bool write_rd_svg(const std::string& path, const std::vector<PlotPanel>& panels,
                  const std::string& x_label, const std::string& y_label);

}  // namespace stereocast::eval
