#pragma once
// Initialisation trials: one object of a scene seen from random cameras (random
// distance, elevation, azimuth, roll and aim), the whole scene rendered around it as
// clutter, with sensor noise; each frame is initialised from scratch and compared
// with the true pose. Shared by the tests and `sensable bench init`.
#include <string>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/init/initializer.h"

namespace sensable::gpu {
class Context;
}

namespace sensable::bench {

struct InitTrialOptions {
  std::string scene;           // scene file
  std::string object;          // the object to initialise
  int trials = 100;
  unsigned seed = 1;
  geometry::CameraModel camera{640, 480, 600, 600, 319.5, 239.5, {}};
  double min_fill = 0.6, max_fill = 1.0;  // of the image's smaller side the object's bounding sphere spans
  double noise_sigma = 3;      // gray levels of Gaussian sensor noise
  double success_cm_per_m = 1; // translation error allowed per metre of distance
  double success_deg = 5;
  init::InitOptions init;
};

struct InitTrial {
  bool ok = false;              // the initialiser reported a pose
  bool correct = false;         // and it is within the success bounds
  double distance_m = 0;
  double translation_error_mm = 0, rotation_error_deg = 0;
  double ms = 0;                // the whole initialisation, SIFT included
  init::InitResult result;
};

struct InitTrials {
  std::vector<InitTrial> trials;
  int correct() const;
  int reported() const;  // poses reported, right or wrong
};

InitTrials runInitTrials(gpu::Context& context, const InitTrialOptions& options);

// The two standard cases: the brick stairs seen from the front, and a printed box
// on a cluttered table (scenes/stairs_brick.json, scenes/cereal_box.json).
InitTrialOptions stairsTrials();
InitTrialOptions boxTrials();

}  // namespace sensable::bench
