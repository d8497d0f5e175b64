#include "tools/perception_plots.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "engine/core/error.h"
#include "tools/plots.h"

namespace sensable::tools {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct SideStyle {
  const char* name;
  std::array<int, 3> rgb;
};
// The thesis draws aware blue and unaware red.
constexpr SideStyle kSides[] = {{"aware", {40, 80, 200}}, {"unaware", {200, 40, 40}}, {"covariance", {40, 150, 60}}};

}  // namespace

std::string writePerceptionPlots(const std::string& json_path, const std::string& dir) {
  std::ifstream in(json_path);
  if (!in) throw InputError(json_path, "plots", "cannot be read");
  json report;
  try {
    in >> report;
  } catch (const json::exception& e) {
    throw InputError(json_path, "plots", std::string("is not JSON: ") + e.what());
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir, "--plots", "cannot be made: " + ec.message());
  std::string written;
  for (const json& scenario : report.at("scenarios")) {
    if (!scenario.contains("aware")) continue;  // no plan: nothing to draw
    const std::string name = scenario.at("name");
    const bool occlusion_course = scenario["aware"].at("terms").size() > 1 &&
                                  std::find(scenario["aware"]["terms"].begin(), scenario["aware"]["terms"].end(), "occlusion") !=
                                      scenario["aware"]["terms"].end();
    const int measure = occlusion_course ? 1 : 0;  // per_step holds [visibility, occlusion, covariance]
    PlotPanel costs{occlusion_course ? "occlusion cost per step" : "visibility cost per step", "cost", {}, {}};
    PlotPanel confidence{"tracker confidence", "", {}, {}}, foot{"stance foot localisation error", "m", {}, {}};
    for (const SideStyle& side : kSides) {
      if (!scenario.contains(side.name)) continue;
      const json& r = scenario[side.name];
      PlotSeries c{side.name, {}, side.rgb};
      for (const json& step : r.at("per_step")) c.values.push_back(double(step.at(std::size_t(measure))));
      costs.series.push_back(c);
      if (r.at("closed_loop").is_null()) continue;
      PlotSeries conf{side.name, {}, side.rgb}, error{side.name, {}, side.rgb};
      for (const json& f : r["closed_loop"].at("log")) {
        conf.values.push_back(double(f.at("confidence")));
        const json& t = f.at("true_foot");
        const json& e = f.at("estimated_foot");
        error.values.push_back(std::hypot(double(t[0]) - double(e[0]), double(t[1]) - double(e[1])));
      }
      confidence.series.push_back(conf);
      foot.series.push_back(error);
    }
    // Pad the sides to one length: NaN leaves the rest of a shorter walk blank.
    for (PlotPanel* panel : {&costs, &confidence, &foot}) {
      std::size_t longest = 0;
      for (const PlotSeries& s : panel->series) longest = std::max(longest, s.values.size());
      for (PlotSeries& s : panel->series) s.values.resize(longest, kNaN);
    }
    const std::string base = (std::filesystem::path(dir) / name).string();
    writeLinePlot(base + "_costs.png", name + ": view cost along the plans", {costs}, "step");
    written += base + "_costs.png\n";
    if (!confidence.series.empty()) {
      writeLinePlot(base + "_loop.png", name + ": the closed loop at 30 Hz", {confidence, foot}, "frame");
      written += base + "_loop.png\n";
    }
  }
  return written;
}

}  // namespace sensable::tools
