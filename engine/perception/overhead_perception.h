#pragma once
// The ASIMO overhead-camera pipeline end to end (thesis 4.2-4.6): a UYVY frame is
// segmented on the GPU (OverheadSegmenter), its blobs are placed in the world and the
// obstacles tracked (OverheadLocaliser), and the planner gets a time-parameterised
// map in which every tracked obstacle moves as estimated.
#include <cstdint>
#include <memory>
#include <span>

#include "engine/maps/timed_map.h"
#include "engine/perception/overhead_localiser.h"
#include "engine/perception/overhead_segmenter.h"

namespace sensable::perception {

struct OverheadPerceptionConfig {
  SegmenterConfig segmenter;
  OverheadLocaliserConfig localiser;
};

class OverheadPerception {
 public:
  // Refuses a localiser class index the segmenter has no class for, and a camera
  // whose size is not the segmenter's, besides what either part refuses.
  OverheadPerception(gpu::Context& context, OverheadPerceptionConfig config);

  OverheadObservation update(double time, std::span<const std::uint8_t> uyvy);
  // `terrain` (a height layer, optionally occupancy) with the tracked obstacles as
  // moving keep-out boxes, on the tracker's clock.
  maps::TimedMap map(maps::GridMap terrain) const;

  const OverheadSegmenter& segmenter() const { return *segmenter_; }
  const OverheadLocaliser& localiser() const { return localiser_; }

 private:
  std::unique_ptr<OverheadSegmenter> segmenter_;
  OverheadLocaliser localiser_;
};

}  // namespace sensable::perception
