#pragma once
// Foot localisation from a tracked landmark (thesis §6.10, §8.7):
//   T(map<-foot) = T(map<-object) T(camera<-object)^-1 T(camera<-foot),
// where T(camera<-foot) comes from the robot's kinematics. A vision result is late:
// the frame was taken some 200 ms before the pose arrives. The localiser keeps a
// history of the kinematic camera-to-foot transforms at the control rate and uses
// the one from when the frame was taken. The delay is found by matching the peaks
// and troughs of the camera's sideways sway as vision sees it and as the kinematics
// give it. Below a confidence threshold (eq. 6.10) it gives no estimate: the walker
// reckons from its last one instead, which drifts (10-15 cm over 20 steps on HRP-2).
#include <Eigen/Geometry>

#include <deque>
#include <optional>
#include <vector>

namespace sensable::robots {

struct FootLocaliserOptions {
  double history = 2.0;          // seconds of kinematics kept
  double min_confidence = 0.45;  // the tracker's "degraded" threshold
  double delay = 0.2;            // seconds from a frame's capture to its pose's arrival, until estimated
};

// A timed signal: one value per sample.
struct SwaySample {
  double time = 0, value = 0;
};

// The times of the signal's peaks and troughs, refined by a parabola through each
// extremum and its neighbours; `peaks` says which is which. Extrema closer than
// `min_separation` seconds to a larger one are dropped (noise).
struct Extremum {
  double time = 0;
  bool peak = true;
};
std::vector<Extremum> extrema(const std::vector<SwaySample>& signal, double min_separation);

// The signal less its mean over `window` seconds round each sample: the sway without
// the walk's slow drift, whose slope would move the extrema.
std::vector<SwaySample> detrended(const std::vector<SwaySample>& signal, double window);

// How much later `late` shows the sway `early` shows: each extremum of `late` is
// paired with the last extremum of the same kind of `early` before it within
// `max_delay`; the median of the differences is then refined to the millisecond by
// the shift within 30 ms of it that lays `late` best on `early` (least squares, any
// constant offset allowed). nullopt without pairs.
std::optional<double> swayDelay(const std::vector<SwaySample>& early, const std::vector<SwaySample>& late, double max_delay,
                                double min_separation = 0.2);

class FootLocaliser {
 public:
  explicit FootLocaliser(const FootLocaliserOptions& options = {});

  // The kinematics at robot time t (the control rate): camera-to-foot, for the stance
  // foot of that moment, which `foot` names (a step count, say).
  void addKinematics(double t, const Eigen::Isometry3d& cam_T_foot, long foot = 0);
  struct Located {
    Eigen::Isometry3d map_T_foot;
    long foot = 0;  // which foot: the one stood on when the frame was taken
  };
  // A tracked pose of the landmark (camera-to-object), arriving at robot time
  // `arrival`, with the tracker's confidence. Returns the foot stood on at the
  // capture in the map frame, or nullopt when the confidence is too low, the
  // kinematics of the capture time have left the history, or a landing falls
  // between the two samples round it.
  std::optional<Located> localise(double arrival, const Eigen::Isometry3d& map_T_object, const Eigen::Isometry3d& cam_T_obj,
                                  double confidence) const;
  // The kinematic camera-to-foot at time t, interpolated between samples of one foot.
  std::optional<std::pair<Eigen::Isometry3d, long>> kinematicsAt(double t) const;

  void setDelay(double seconds) { options_.delay = seconds; }
  double delay() const { return options_.delay; }

 private:
  FootLocaliserOptions options_;
  struct Sample {
    double time;
    Eigen::Isometry3d cam_T_foot;
    long foot;
  };
  std::deque<Sample> history_;
};

}  // namespace sensable::robots
