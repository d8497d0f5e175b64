#pragma once
// The stairs shape (render::stairs) as a ViSP .cao model, so ViSP's tracker sees the
// same object as ours. ViSP tracks every polygon side as a line, so each planar face
// is one polygon: the side profiles are single (non-convex) polygons rather than the
// per-step columns our mesh is built from, whose shared sides are no edges at all.
#include <string>

namespace sensable::bench {

std::string stairsCao(int steps, double width, double rise, double run);

}  // namespace sensable::bench
