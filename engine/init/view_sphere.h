#pragma once
// Where initialisation's model views are rendered from: a band of the view sphere
// around the model. Apart from model_views.h so that option structs (the CLI's, a
// benchmark suite's) can hold one without the renderer's headers.

namespace sensable::init {

struct ViewSphere {
  int views = 12;
  double min_elevation_deg = 10, max_elevation_deg = 60;  // above the model frame's x-y plane (z up)
  double min_azimuth_deg = 0, max_azimuth_deg = 360;
  double fill = 0.6;  // fraction of the smaller image side the model's bounding sphere spans
};

}  // namespace sensable::init
