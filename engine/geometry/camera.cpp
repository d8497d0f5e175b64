#include "engine/geometry/camera.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <filesystem>

#include "engine/core/error.h"

namespace sensable::geometry {

bool CameraModel::hasDistortion() const {
  for (double d : distortion)
    if (d != 0.0) return true;
  return false;
}

void CameraModel::validate(const std::string& source) const {
  if (width <= 0 || height <= 0)
    throw InputError(source, "image_width/image_height",
                     "must be positive, got " + std::to_string(width) + "x" + std::to_string(height));
  const double k[] = {fx, fy, cx, cy};
  const char* names[] = {"fx", "fy", "cx", "cy"};
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(k[i])) throw InputError(source, names[i], "is not a finite number");
  if (fx <= 0 || fy <= 0) throw InputError(source, "fx/fy", "focal lengths must be positive");
  const std::size_t n = distortion.size();
  if (n != 0 && n != 4 && n != 5 && n != 8)
    throw InputError(source, "distortion_coefficients",
                     "expected 0, 4, 5 or 8 coefficients (k1 k2 p1 p2 [k3 [k4 k5 k6]]), got " + std::to_string(n));
  for (double d : distortion)
    if (!std::isfinite(d)) throw InputError(source, "distortion_coefficients", "contains a non-finite value");
}

CameraModel loadCamera(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "file", "does not exist");
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) throw InputError(path, "file", "cannot be opened");
  } catch (const cv::Exception& e) {
    throw InputError(path, "file", std::string("is not a valid OpenCV YAML/XML file: ") + e.msg);
  }
  CameraModel cam;
  cv::Mat k, d;
  try {
    fs["camera_matrix"] >> k;
    fs["distortion_coefficients"] >> d;
    fs["image_width"] >> cam.width;
    fs["image_height"] >> cam.height;
  } catch (const cv::Exception& e) {
    throw InputError(path, "camera", std::string("could not be read: ") + e.msg);
  }
  if (k.empty()) throw InputError(path, "camera_matrix", "is missing");
  if (k.rows != 3 || k.cols != 3) throw InputError(path, "camera_matrix", "must be 3x3");
  k.convertTo(k, CV_64F);
  cam.fx = k.at<double>(0, 0);
  cam.fy = k.at<double>(1, 1);
  cam.cx = k.at<double>(0, 2);
  cam.cy = k.at<double>(1, 2);
  if (!d.empty()) {
    if (d.rows != 1 && d.cols != 1) throw InputError(path, "distortion_coefficients", "must be a vector");
    d.convertTo(d, CV_64F);
    d = d.reshape(1, 1);
    cam.distortion.assign(d.ptr<double>(), d.ptr<double>() + d.cols);
  }
  cam.validate(path);
  return cam;
}

}  // namespace sensable::geometry
