#include "tools/plots.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/error.h"

namespace sensable::tools {
namespace {

const cv::Scalar kInk(40, 40, 40), kGrid(220, 220, 220), kShade(225, 225, 255);

cv::Scalar bgrOf(const std::array<int, 3>& rgb) { return cv::Scalar(rgb[2], rgb[1], rgb[0]); }

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.45, cv::Scalar colour = kInk) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

std::string formatted(double v) {
  char s[32];
  std::snprintf(s, sizeof s, std::abs(v) >= 100 ? "%.0f" : (std::abs(v) >= 10 ? "%.1f" : "%.2f"), v);
  return s;
}

// A tick step of 1, 2 or 5 times a power of ten giving about four intervals.
double niceStep(double range) {
  const double raw = range / 4, power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * power >= raw) return m * power;
  return 10 * power;
}

void save(const std::string& path, const cv::Mat& img) {
  if (!cv::imwrite(path, img)) throw InputError(path, "plot", "cannot be written");
}

void drawPanel(cv::Mat& img, cv::Rect area, const PlotPanel& panel, std::size_t frames) {
  double top = 0;
  for (const PlotSeries& s : panel.series)
    for (double v : s.values)
      if (std::isfinite(v)) top = std::max(top, v);
  if (!(top > 0)) top = 1;
  const double step = niceStep(top);
  top = std::ceil(top / step) * step;
  const auto x_of = [&](std::size_t f) { return area.x + int(std::lround(double(f) * area.width / double(std::max<std::size_t>(frames - 1, 1)))); };
  const auto y_of = [&](double v) { return area.y + area.height - int(std::lround(v / top * area.height)); };
  for (std::size_t f = 0; f < panel.shaded.size() && f < frames; ++f)
    if (panel.shaded[f]) cv::rectangle(img, cv::Point(x_of(f), area.y), cv::Point(x_of(f + 1), area.y + area.height), kShade, cv::FILLED);
  for (double v = 0; v <= top + 1e-9 * top; v += step) {
    cv::line(img, cv::Point(area.x, y_of(v)), cv::Point(area.x + area.width, y_of(v)), kGrid, 1);
    text(img, formatted(v), cv::Point(area.x - 48, y_of(v) + 4), 0.4);
  }
  cv::rectangle(img, area, kInk, 1);
  text(img, panel.title + (panel.unit.empty() ? "" : " (" + panel.unit + ")"), cv::Point(area.x, area.y - 8), 0.5);
  int legend_x = area.x + area.width - 10;
  for (auto it = panel.series.rbegin(); it != panel.series.rend(); ++it) {
    int baseline = 0;
    const int w = cv::getTextSize(it->label, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline).width;
    legend_x -= w + 30;
    cv::line(img, cv::Point(legend_x, area.y - 12), cv::Point(legend_x + 18, area.y - 12), bgrOf(it->rgb), 2);
    text(img, it->label, cv::Point(legend_x + 22, area.y - 8));
  }
  for (const PlotSeries& s : panel.series)
    for (std::size_t f = 1; f < s.values.size() && f < frames; ++f)
      if (std::isfinite(s.values[f - 1]) && std::isfinite(s.values[f]))
        cv::line(img, cv::Point(x_of(f - 1), y_of(s.values[f - 1])), cv::Point(x_of(f), y_of(s.values[f])), bgrOf(s.rgb), 2, cv::LINE_AA);
}

}  // namespace

void writeLinePlot(const std::string& path, const std::string& title, const std::vector<PlotPanel>& panels,
                   const std::string& axis) {
  std::size_t frames = 0;
  for (const PlotPanel& p : panels)
    for (const PlotSeries& s : p.series) frames = std::max(frames, s.values.size());
  const int width = 900, panel_height = 200, gap = 60, left = 70, right = 20;
  cv::Mat img(50 + int(panels.size()) * (panel_height + gap), width, CV_8UC3, cv::Scalar(255, 255, 255));
  text(img, title, cv::Point(left, 24), 0.6);
  for (std::size_t i = 0; i < panels.size(); ++i)
    drawPanel(img, cv::Rect(left, 60 + int(i) * (panel_height + gap), width - left - right, panel_height), panels[i], frames);
  text(img, axis + " (0 to " + std::to_string(frames == 0 ? 0 : frames - 1) + ")", cv::Point(width / 2 - 60, img.rows - 12));
  save(path, img);
}

void writeBarChart(const std::string& path, const std::string& title, const std::string& unit, const std::vector<Bar>& bars) {
  const int width = 900, row = 26, left = 220, right = 90;
  cv::Mat img(60 + int(bars.size()) * row + 20, width, CV_8UC3, cv::Scalar(255, 255, 255));
  text(img, title + " (" + unit + ")", cv::Point(20, 28), 0.6);
  double top = 0;
  for (const Bar& b : bars) top = std::max(top, b.value);
  if (!(top > 0)) top = 1;
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const int y = 50 + int(i) * row, length = int(std::lround(std::max(0.0, bars[i].value) / top * (width - left - right)));
    text(img, bars[i].label, cv::Point(20, y + 16));
    cv::rectangle(img, cv::Rect(left, y + 3, std::max(length, 1), row - 8), cv::Scalar(180, 120, 40), cv::FILLED);
    text(img, formatted(bars[i].value), cv::Point(left + length + 6, y + 16));
  }
  save(path, img);
}

}  // namespace sensable::tools
