#include "engine/track/tracker_config.h"

#include <filesystem>

#include "engine/core/error.h"
#include "engine/core/yaml_reader.h"

namespace sensable::track {
namespace {

// Applies the keys of a parsed configuration document to c; `path` names its source.
TrackerConfig applyKeys(const YAML::Node& root, const std::string& path, TrackerConfig c) {
  const YamlReader r(path, "tracker setting");
  using Handler = YamlReader::Handler;
  auto number = [&r](double& out) { return Handler([&r, &out](const YAML::Node& n, const std::string& f) { out = r.get<double>(n, f); }); };
  auto integer = [&r](int& out) { return Handler([&r, &out](const YAML::Node& n, const std::string& f) { out = r.get<int>(n, f); }); };
  auto flag = [&r](bool& out) { return Handler([&r, &out](const YAML::Node& n, const std::string& f) { out = r.get<bool>(n, f); }); };
  auto group = [&r](std::map<std::string, Handler> handlers) {
    return Handler([&r, handlers](const YAML::Node& n, const std::string& f) { r.map(n, f, handlers); });
  };
  r.map(root, "", {{"tracker", group({
      {"outer_iterations", integer(c.outer_iterations)},
      {"max_nodes", integer(c.max_nodes)},
      {"roi_margin", integer(c.roi_margin)},
      {"gpu_timestamps", flag(c.gpu_timestamps)},
      {"nodes", group({{"spacing", number(c.nodes.spacing)}, {"margin", number(c.nodes.margin)},
                       {"depth_tolerance", number(c.nodes.depth_tolerance)},
                       {"raycast_triangles", integer(c.nodes.raycast_triangles)}})},
      {"search", group({{"cutoff", integer(c.search.cutoff)}, {"hypotheses", integer(c.search.hypotheses)},
                        {"check_direction", flag(c.search.check_direction)}, {"max_angle_deg", number(c.search.max_angle_deg)},
                        {"subpixel", flag(c.search.subpixel)}})},
      {"canny", group({{"sigma", number(c.canny.sigma)}, {"low", number(c.canny.low)}, {"high", number(c.canny.high)},
                       {"hysteresis_rounds", integer(c.hysteresis_rounds)}})},
      {"irls", group({{"max_iterations", integer(c.irls.max_iterations)}, {"tolerance", number(c.irls.tolerance)},
                      {"start_from_all_hypotheses", flag(c.irls.start_from_all_hypotheses)}})},
      {"edges", group({{"crease_angle_deg", number(c.edges.crease_angle_deg)}, {"short_edge_sigmas", number(c.edges.short_edge_sigmas)}})},
      {"confidence", group({{"lost_below", number(c.lost_below)}, {"degraded_below", number(c.degraded_below)}})},
      {"filter", group({{"enabled", flag(c.use_filter)},
                        {"process_noise", number(c.filter.process_noise)},
                        {"moving_camera", Handler([&r, &c](const YAML::Node& n, const std::string& f) {
                           c.filter.frame = r.get<bool>(n, f) ? MotionFrame::Camera : MotionFrame::Object;
                         })}})},
  })}});
  return c;
}

}  // namespace

TrackerConfig loadTrackerConfig(const std::string& path, TrackerConfig base) {
  return applyKeys(loadYamlFile(path, "tracker configuration"), path, std::move(base));
}

TrackerConfig parseTrackerConfig(const std::string& yaml, const std::string& source, TrackerConfig base) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ParseError(source, e.mark.line + 1, e.msg);
  }
  if (root.IsNull()) return base;
  return applyKeys(root, source, std::move(base));
}

}  // namespace sensable::track
