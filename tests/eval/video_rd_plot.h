// Rate–distortion curves as a small SVG (no plotting library is assumed on the machines that
// run the evaluation): one panel per source, rate on a log axis, one polyline per coding.
#pragma once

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

// False when the file cannot be written.
bool write_rd_svg(const std::string& path, const std::vector<PlotPanel>& panels,
                  const std::string& x_label, const std::string& y_label);

}  // namespace stereocast::eval
