#pragma once
// PNG charts for benchmark reports, drawn with OpenCV (kept out of this header):
// line panels over frames, and horizontal bars.
#include <array>
#include <string>
#include <vector>

namespace sensable::tools {

struct PlotSeries {
  std::string label;
  std::vector<double> values;  // one per frame; NaN leaves a gap
  std::array<int, 3> rgb{0, 0, 0};
};

struct PlotPanel {
  std::string title, unit;
  std::vector<PlotSeries> series;
  std::vector<bool> shaded;  // frames to shade (e.g. lost), or empty
};

// Panels stacked over a shared axis of frames (or of whatever `axis` names), each
// scaled to its own data (from zero). Throws InputError naming `path` when it cannot
// be written.
void writeLinePlot(const std::string& path, const std::string& title, const std::vector<PlotPanel>& panels,
                   const std::string& axis = "frame");

struct Bar {
  std::string label;
  double value = 0;
};

// One horizontal bar per entry, longest scaled to the width, each labelled with its value.
void writeBarChart(const std::string& path, const std::string& title, const std::string& unit, const std::vector<Bar>& bars);

}  // namespace sensable::tools
