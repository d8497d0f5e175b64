#include "engine/perception/overhead_perception.h"

#include <string>

#include "engine/core/error.h"

namespace sensable::perception {
namespace {

const OverheadPerceptionConfig& checked(const OverheadPerceptionConfig& c) {
  const int classes = int(c.segmenter.classes.size());
  std::vector<int> used = c.localiser.obstacles;
  used.insert(used.end(), {c.localiser.robot_front, c.localiser.robot_back, c.localiser.goal});
  for (const int k : used)
    if (k < 0 || k >= classes)
      throw InputError("overhead perception", "class index", std::to_string(k) + " has no colour class (there are " +
                                                                 std::to_string(classes) + ")");
  if (c.localiser.camera.width != c.segmenter.width || c.localiser.camera.height != c.segmenter.height)
    throw InputError("overhead perception", "camera", "calibration is " + std::to_string(c.localiser.camera.width) + "x" +
                                                          std::to_string(c.localiser.camera.height) + " but frames are " +
                                                          std::to_string(c.segmenter.width) + "x" + std::to_string(c.segmenter.height));
  return c;
}

}  // namespace

OverheadPerception::OverheadPerception(gpu::Context& context, OverheadPerceptionConfig config)
    : segmenter_(std::make_unique<OverheadSegmenter>(context, checked(config).segmenter)), localiser_(config.localiser) {}

OverheadObservation OverheadPerception::update(double time, std::span<const std::uint8_t> uyvy) {
  return localiser_.update(time, segmenter_->segment(uyvy));
}

maps::TimedMap OverheadPerception::map(maps::GridMap terrain) const { return maps::TimedMap(std::move(terrain), localiser_.tracker().obstacles()); }

}  // namespace sensable::perception
