#pragma once
// The charts of `sensable bench perception-footsteps --plots DIR`, from its JSON: per
// scenario, the view cost of each step along each side's plan (thesis Figs. 8.10,
// 8.14 and 8.22: visibility, or occlusion on the occlusion course), and over the
// closed loop's frames the tracker's confidence and the foot's localisation error.
#include <string>

namespace sensable::tools {

// Writes DIR/<scenario>_costs.png and DIR/<scenario>_loop.png; returns the paths
// written, one per line. Throws InputError naming the file it cannot read or write.
std::string writePerceptionPlots(const std::string& json_path, const std::string& dir);

}  // namespace sensable::tools
