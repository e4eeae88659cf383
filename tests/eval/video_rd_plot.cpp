#include "video_rd_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace stereocast::eval {
namespace {

constexpr double kPanelWidth = 460, kPanelHeight = 340;
constexpr double kLeft = 60, kRight = 20, kTop = 36, kBottom = 50;

std::string number(double v, const char* format = "%.4g") {
  char text[32];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

std::string escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else
      out += c;
  }
  return out;
}

// Both axes' ranges over every point of the panel: rate in whole decades (1-2-5 labels), the
// quality rounded out to whole dB.
struct Axes {
  double log_lo = 0, log_hi = 1, q_lo = 0, q_hi = 1;
  double x(double rate) const {
    return kLeft + (std::log10(rate) - log_lo) / (log_hi - log_lo) * (kPanelWidth - kLeft - kRight);
  }
  double y(double q) const {
    return kTop + (q_hi - q) / (q_hi - q_lo) * (kPanelHeight - kTop - kBottom);
  }
};

Axes axes_of(const PlotPanel& panel) {
  double r_lo = std::numeric_limits<double>::max(), r_hi = 0;
  double q_lo = std::numeric_limits<double>::max(), q_hi = -q_lo;
  for (const PlotSeries& s : panel.series)
    for (const RatePoint& p : s.points) {
      r_lo = std::min(r_lo, p.rate), r_hi = std::max(r_hi, p.rate);
      q_lo = std::min(q_lo, p.quality), q_hi = std::max(q_hi, p.quality);
    }
  Axes a;
  if (r_hi <= 0) return a;
  a.log_lo = std::floor(std::log10(r_lo));
  a.log_hi = std::max(a.log_lo + 1, std::ceil(std::log10(r_hi)));
  a.q_lo = std::floor(q_lo - 0.5);
  a.q_hi = std::max(a.q_lo + 1, std::ceil(q_hi + 0.5));
  return a;
}

void draw_grid(std::ostringstream& svg, const Axes& a) {
  const double plot_bottom = kPanelHeight - kBottom;
  for (double d = a.log_lo; d <= a.log_hi + 1e-9; ++d)
    for (const double m : {1.0, 2.0, 5.0}) {
      const double rate = m * std::pow(10.0, d);
      if (std::log10(rate) > a.log_hi + 1e-9) break;
      const double x = a.x(rate);
      svg << "<line x1='" << x << "' y1='" << kTop << "' x2='" << x << "' y2='" << plot_bottom
          << "' stroke='#ddd'/>\n";
      // Beyond three decades the 2 and 5 labels would run into each other.
      if (m == 1 || a.log_hi - a.log_lo <= 3)
        svg << "<text x='" << x << "' y='" << plot_bottom + 16 << "' text-anchor='middle'>"
            << number(rate, "%g") << "</text>\n";
    }
  const double step = a.q_hi - a.q_lo > 12 ? 4 : a.q_hi - a.q_lo > 6 ? 2 : 1;
  for (double q = a.q_lo; q <= a.q_hi + 1e-9; q += step) {
    const double y = a.y(q);
    svg << "<line x1='" << kLeft << "' y1='" << y << "' x2='" << kPanelWidth - kRight << "' y2='"
        << y << "' stroke='#ddd'/>\n<text x='" << kLeft - 6 << "' y='" << y + 4
        << "' text-anchor='end'>" << q << "</text>\n";
  }
}

void draw_series(std::ostringstream& svg, const Axes& a, const PlotSeries& s, int index,
                 int count) {
  std::vector<RatePoint> points = s.points;
  std::sort(points.begin(), points.end(),
            [](const RatePoint& p, const RatePoint& q) { return p.rate < q.rate; });
  svg << "<polyline fill='none' stroke-width='2' stroke='" << s.colour << "' points='";
  for (const RatePoint& p : points) svg << a.x(p.rate) << ',' << a.y(p.quality) << ' ';
  svg << "'/>\n";
  for (const RatePoint& p : points)
    svg << "<circle r='3' fill='" << s.colour << "' cx='" << a.x(p.rate) << "' cy='"
        << a.y(p.quality) << "'/>\n";
  // The legend in the bottom-right corner, where rate–distortion curves never go (high rate,
  // low quality).
  const double ly = kPanelHeight - kBottom - 8 - 16 * (count - 1 - index);
  svg << "<rect x='" << kPanelWidth - kRight - 150 << "' y='" << ly - 8
      << "' width='12' height='4' fill='" << s.colour << "'/>\n<text x='"
      << kPanelWidth - kRight - 134 << "' y='" << ly - 2 << "'>" << escaped(s.name) << "</text>\n";
}

}  // namespace

PlotPanel coding_panel(const std::string& title, const std::vector<PlotRow>& rows) {
  PlotPanel p;
  p.title = title;
  const std::pair<const char*, PlotSeries> families[] = {
      {"video", {"video (GOP 1 s)", "#d62728", {}}},
      {"all-intra", {"HEVC all-intra", "#1f77b4", {}}},
      {"jpeg", {"JPEG intra", "#2ca02c", {}}},
      {"lossless", {"lossless", "#000000", {}}}};
  for (const auto& [family, series] : families) {
    p.series.push_back(series);
    for (const PlotRow& r : rows)
      if (r.family == family) p.series.back().points.push_back(r.point);
  }
  return p;
}

std::optional<std::vector<PlotPanel>> panels_from_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  const auto split = [](const std::string& text) {
    std::vector<std::string> cells;
    std::stringstream ss(text);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    return cells;
  };
  const std::vector<std::string> header = split(line);
  const auto column = [&](const char* name) {
    return std::size_t(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t source = column("source"), coding = column("coding"), w = column("width"),
                    h = column("height"), frames = column("frames"), rate = column("mbps"),
                    quality = column("psnr_all");
  std::vector<std::string> titles;
  std::vector<std::vector<PlotRow>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> c = split(line);
    if (c.size() != header.size()) return std::nullopt;
    const std::string title = c[source] + " (" + c[w] + "x" + c[h] + ", " + c[frames] + " frames)";
    if (titles.empty() || titles.back() != title) titles.push_back(title), rows.emplace_back();
    rows.back().push_back({c[coding], {std::atof(c[rate].c_str()), std::atof(c[quality].c_str())}});
  }
  std::vector<PlotPanel> panels;
  for (std::size_t i = 0; i < titles.size(); ++i)
    panels.push_back(coding_panel(titles[i], rows[i]));
  return panels;
}

bool write_rd_svg(const std::string& path, const std::vector<PlotPanel>& panels,
                  const std::string& x_label, const std::string& y_label) {
  std::ostringstream svg;
  const double width = kPanelWidth * double(panels.size());
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << kPanelHeight
      << "' font-family='sans-serif' font-size='11'>\n"
      << "<rect width='100%' height='100%' fill='white'/>\n";
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const PlotPanel& panel = panels[i];
    const Axes a = axes_of(panel);
    svg << "<g transform='translate(" << kPanelWidth * double(i) << ",0)'>\n";
    draw_grid(svg, a);
    svg << "<rect x='" << kLeft << "' y='" << kTop << "' width='" << kPanelWidth - kLeft - kRight
        << "' height='" << kPanelHeight - kTop - kBottom
        << "' fill='none' stroke='#444'/>\n<text x='" << kPanelWidth / 2
        << "' y='20' text-anchor='middle' font-size='13'>" << escaped(panel.title)
        << "</text>\n<text x='" << (kLeft + kPanelWidth - kRight) / 2 << "' y='"
        << kPanelHeight - 12 << "' text-anchor='middle'>" << escaped(x_label)
        << "</text>\n<text transform='translate(16," << kPanelHeight / 2
        << ") rotate(-90)' text-anchor='middle'>" << escaped(y_label) << "</text>\n";
    for (std::size_t s = 0; s < panel.series.size(); ++s)
      draw_series(svg, a, panel.series[s], int(s), int(panel.series.size()));
    svg << "</g>\n";
  }
  svg << "</svg>\n";
  std::ofstream out(path, std::ios::binary);
  out << svg.str();
  out.close();
  return bool(out);
}

}  // namespace stereocast::eval
