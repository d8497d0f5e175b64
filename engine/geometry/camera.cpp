#include "engine/geometry/camera.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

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

namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "file", "cannot be opened");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The number in <tag>...</tag> inside `text`, if present.
std::optional<double> xmlNumber(const std::string& path, const std::string& text, const std::string& tag) {
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  const std::size_t a = text.find(open);
  if (a == std::string::npos) return std::nullopt;
  const std::size_t b = text.find(close, a);
  if (b == std::string::npos) throw InputError(path, tag, "is not closed");
  try {
    std::size_t used = 0;
    const std::string value = text.substr(a + open.size(), b - a - open.size());
    const double v = std::stod(value, &used);
    if (value.find_first_not_of(" \t\r\n", used) != std::string::npos) throw std::invalid_argument(value);
    return v;
  } catch (const std::exception&) {
    throw InputError(path, tag, "is not a number");
  }
}

CameraModel loadVispXml(const std::string& path, const std::string& text, int fallback_width, int fallback_height) {
  const std::size_t camera = text.find("<camera>");
  const std::string block = text.substr(camera, text.find("</camera>", camera) - camera);
  CameraModel cam;
  const char* required[] = {"px", "py", "u0", "v0"};
  double values[4];
  for (int i = 0; i < 4; ++i) {
    const auto v = xmlNumber(path, block, required[i]);
    if (!v) throw InputError(path, std::string("camera.") + required[i], "is missing");
    values[i] = *v;
  }
  cam.fx = values[0], cam.fy = values[1], cam.cx = values[2], cam.cy = values[3];
  if (const auto kud = xmlNumber(path, block, "kud"); kud && *kud != 0) cam.distortion = {*kud, 0, 0, 0};
  const auto w = xmlNumber(path, text, "image_width"), h = xmlNumber(path, text, "image_height");
  cam.width = w ? int(*w) : fallback_width;
  cam.height = h ? int(*h) : fallback_height;
  if (cam.width <= 0 || cam.height <= 0)
    throw InputError(path, "image_width/image_height", "are not in the file; give the frame size");
  return cam;
}

// The numbers of a ROS YAML list `key: [a, b, ...]` under `section:` (or at the top).
std::vector<double> rosList(const std::string& path, const std::string& text, const std::string& section) {
  const std::size_t at = text.find(section + ":");
  if (at == std::string::npos) throw InputError(path, section, "is missing");
  const std::size_t data = text.find("data:", at), open = text.find('[', data), close = text.find(']', open);
  if (data == std::string::npos || open == std::string::npos || close == std::string::npos)
    throw InputError(path, section + ".data", "is missing or not a [list]");
  std::vector<double> out;
  std::stringstream s(text.substr(open + 1, close - open - 1));
  std::string item;
  while (std::getline(s, item, ',')) {
    if (item.find_first_not_of(" \t\r\n") == std::string::npos) continue;
    try {
      out.push_back(std::stod(item));
    } catch (const std::exception&) {
      throw InputError(path, section + ".data", "holds '" + item + "', not a number");
    }
  }
  return out;
}

int rosInt(const std::string& path, const std::string& text, const std::string& key) {
  const std::size_t at = text.find(key + ":");
  if (at == std::string::npos) throw InputError(path, key, "is missing");
  try {
    return std::stoi(text.substr(at + key.size() + 1));
  } catch (const std::exception&) {
    throw InputError(path, key, "is not a whole number");
  }
}

CameraModel loadRosYaml(const std::string& path, const std::string& text) {
  CameraModel cam;
  cam.width = rosInt(path, text, "image_width");
  cam.height = rosInt(path, text, "image_height");
  const std::vector<double> k = rosList(path, text, "camera_matrix");
  if (k.size() != 9) throw InputError(path, "camera_matrix.data", "needs 9 numbers");
  cam.fx = k[0], cam.cx = k[2], cam.fy = k[4], cam.cy = k[5];
  if (text.find("distortion_coefficients:") != std::string::npos) cam.distortion = rosList(path, text, "distortion_coefficients");
  return cam;
}

// A calibration matrix no bigger than rows x cols. OpenCV allocates whatever size a
// file states before it reads the data, so a stated size is checked first.
cv::Mat smallMatrix(const cv::FileStorage& fs, const std::string& path, const std::string& name, int rows, int cols) {
  const cv::FileNode node = fs[name];
  if (node.empty() || node.isNone()) return {};
  if (!node.isMap()) throw InputError(path, name, "must be an opencv-matrix (rows, cols, dt, data)");
  const cv::FileNode r = node["rows"], c = node["cols"];
  if (!r.isInt() || !c.isInt() || int(r) < 1 || int(c) < 1 || int(r) > rows || int(c) > cols)
    throw InputError(path, name, "rows and cols must be whole numbers, at most " + std::to_string(rows) + " x " + std::to_string(cols));
  cv::Mat m;
  node >> m;
  return m;
}

CameraModel loadOpenCv(const std::string& path) {
  cv::FileStorage fs;
  CameraModel cam;
  cv::Mat k, d;
  // OpenCV's parser throws cv::Exception for most bad files, and std::length_error
  // or the like for some (fuzzing found them); each becomes one InputError.
  try {
    if (!fs.open(path, cv::FileStorage::READ)) throw InputError(path, "file", "cannot be opened");
    k = smallMatrix(fs, path, "camera_matrix", 3, 3);
    d = smallMatrix(fs, path, "distortion_coefficients", 14, 14);  // OpenCV's longest model has 14
    fs["image_width"] >> cam.width;
    fs["image_height"] >> cam.height;
  } catch (const InputError&) {
    throw;
  } catch (const cv::Exception& e) {
    throw InputError(path, "file", std::string("is not a valid OpenCV YAML/XML camera file: ") + e.msg);
  } catch (const std::exception& e) {
    throw InputError(path, "file", std::string("is not a valid OpenCV YAML/XML camera file: ") + e.what());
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
  return cam;
}

}  // namespace

CameraModel loadCamera(const std::string& path, int fallback_width, int fallback_height) {
  if (!std::filesystem::exists(path)) throw InputError(path, "file", "does not exist");
  const std::string text = readText(path);
  CameraModel cam;
  if (text.find("<camera>") != std::string::npos && text.find("<px>") != std::string::npos)
    cam = loadVispXml(path, text, fallback_width, fallback_height);
  else if (text.find("%YAML") == std::string::npos && text.find("<opencv_storage>") == std::string::npos &&
           text.find("camera_matrix:") != std::string::npos && text.find("data:") != std::string::npos)
    cam = loadRosYaml(path, text);
  else
    cam = loadOpenCv(path);
  cam.validate(path);
  return cam;
}

}  // namespace sensable::geometry
