// The baseline's stand-in when ViSP is not installed: the bench reports it skipped.
#include "bench/visp_baseline.h"

namespace sensable::bench {

bool vispAvailable() { return false; }

std::string vispVersion() { return {}; }

VispRun runVisp(const std::string&, const geometry::CameraModel&, const std::vector<const std::uint8_t*>&, const Eigen::Isometry3d&,
                const VispSettings&) {
  VispRun run;
  run.skipped = "ViSP (libvisp-mbt-dev) was not found when Sensable was configured";
  return run;
}

}  // namespace sensable::bench
