#pragma once
// Pinhole camera with OpenCV's distortion model: x right, y down, z forward, pixel
// centres at integer coordinates. Distortion coefficients are in OpenCV order
// (k1, k2, p1, p2[, k3[, k4, k5, k6]]).
#include <string>
#include <vector>

namespace sensable::geometry {

struct CameraModel {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::vector<double> distortion;  // 0, 4, 5 or 8 coefficients

  bool hasDistortion() const;
  // Throws InputError naming `source` and the offending field.
  void validate(const std::string& source = "camera") const;
};

// Reads an OpenCV calibration file (YAML or XML as written by cv::FileStorage, e.g. by
// calibrateCamera samples): camera_matrix, distortion_coefficients, image_width,
// image_height.
CameraModel loadCamera(const std::string& path);

}  // namespace sensable::geometry
