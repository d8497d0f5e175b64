#pragma once
// The stairs shape (render::stairs) as a ViSP .cao model, so ViSP's tracker sees the
// same object as ours. ViSP tracks every polygon side as a line, so each planar face
// is one polygon: the side profiles are single (non-convex) polygons rather than the
// per-step columns our mesh is built from, whose shared sides are no edges at all.
#include <string>

namespace sensable::bench {

std::string stairsCao(int steps, double width, double rise, double run);

// Writes the .cao of a scene file's first object, which must be a stairs shape, to
// path_prefix + ".stairs.cao" and returns that path (InputError otherwise).
std::string writeStairsCao(const std::string& scene_path, const std::string& path_prefix);

}  // namespace sensable::bench
