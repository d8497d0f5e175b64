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

// Reads a calibration file, recognised by its content:
// - OpenCV YAML or XML as cv::FileStorage writes it: camera_matrix,
//   distortion_coefficients, image_width, image_height;
// - ROS camera_info YAML: image_width, image_height, camera_matrix.data,
//   distortion_coefficients.data (plumb_bob);
// - ViSP XML: <camera> with <px> <py> <u0> <v0> and optionally <kud> (ViSP's radial
//   coefficient, OpenCV's k1). ViSP files may give no image size: then
//   `fallback_width` x `fallback_height` is used (the frames' size), or it is an error.
CameraModel loadCamera(const std::string& path, int fallback_width = 0, int fallback_height = 0);

}  // namespace sensable::geometry
