#pragma once
// Per-frame reference poses (ground truth, or another tracker's output) in the formats
// a benchmark suite may name, all cam_T_obj in metres:
// - "matrices": one pose file per frame (4x4 row-major or ViSP .pos, as loadPose),
//   named by a printf pattern with one integer conversion, e.g. "gt/%04d.txt";
// - "tum": a TUM RGB-D trajectory, lines "timestamp tx ty tz qx qy qz qw", '#'
//   comments; each frame takes the line whose timestamp is nearest its own, if within
//   the tolerance;
// - "poses": what `sensable track --poses-out` writes, lines
//   "[object] frame tx ty tz qx qy qz qw confidence" (the object index only when
//   several objects were tracked);
// - "sequence_csv": the ground_truth.csv of `sensable render-sequence`, lines
//   "frame,time,object,tx,ty,tz,qx,qy,qz,qw" after a header, the object by name.
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace sensable::eval {

enum class PoseFormat { Matrices, Tum, Poses, SequenceCsv };

// "matrices", "tum", "poses" or "sequence_csv"; InputError naming `source` otherwise.
PoseFormat poseFormatNamed(const std::string& name, const std::string& source);

struct ReferenceSpec {
  PoseFormat format = PoseFormat::Poses;
  std::string path;          // file, or the pattern for matrices
  int first_index = 0;       // matrices: the number of frame 0
  int object = 0;            // poses: which object's lines
  std::string object_name{};  // sequence_csv: which object's lines
  double time_tolerance = 0.005;  // tum: seconds
};

// Poses for `frame_times.size()` frames (times in seconds, used by "tum"); frames
// without a reference stay empty. Malformed lines raise ParseError (file:line), a
// missing file InputError; a reference that covers no frame at all is an error too.
std::vector<std::optional<Eigen::Isometry3d>> loadReferencePoses(const ReferenceSpec& spec, const std::vector<double>& frame_times);

}  // namespace sensable::eval
