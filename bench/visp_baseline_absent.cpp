// The baseline's stand-in when ViSP is not installed: the bench reports it skipped.
#include <stdexcept>

#include "bench/visp_baseline.h"

namespace sensable::bench {

struct VispTracker::Impl {};

VispTracker::VispTracker(const std::string&, const geometry::CameraModel&, const Eigen::Isometry3d&, const VispSettings&) {
  throw std::runtime_error("ViSP (libvisp-mbt-dev) was not found when Sensable was configured");
}

VispTracker::~VispTracker() = default;
double VispTracker::track(const std::uint8_t*) { return 0; }
Eigen::Isometry3d VispTracker::pose() const { return Eigen::Isometry3d::Identity(); }
int VispTracker::movingEdges() const { return 0; }
std::string VispTracker::version() { return {}; }

}  // namespace sensable::bench
