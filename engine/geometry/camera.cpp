#include "engine/geometry/camera.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "engine/core/error.h"
#include "engine/core/file_exists.h"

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

// OpenCV's FileStorage layout (XML or YAML), read without OpenCV's parser: fuzzing
// crashed it on malformed files (a NULL read inside FileStorage::open, OpenCV 4.6),
// and it allocates whatever size a file states. A calibration file is user input.
struct StoredMatrix {
  int rows = 0, cols = 0;
  std::vector<double> data;
};

// A matrix of at most max_rows x max_cols whose data holds rows * cols numbers.
StoredMatrix checkedMatrix(const std::string& path, const std::string& name, double rows, double cols, std::vector<double> data,
                           int max_rows, int max_cols) {
  if (rows != std::floor(rows) || cols != std::floor(cols) || rows < 1 || cols < 1 || rows > max_rows || cols > max_cols)
    throw InputError(path, name, "rows and cols must be whole numbers, at most " + std::to_string(max_rows) + " x " + std::to_string(max_cols));
  StoredMatrix m{int(rows), int(cols), std::move(data)};
  if (m.data.size() != std::size_t(m.rows) * std::size_t(m.cols))
    throw InputError(path, name + ".data", "holds " + std::to_string(m.data.size()) + " numbers, not rows x cols = " + std::to_string(m.rows * m.cols));
  return m;
}

// The numbers of an XML element's text, separated by blanks.
std::vector<double> xmlNumbers(const std::string& path, const std::string& field, const std::string& text) {
  std::vector<double> out;
  std::istringstream in(text);
  std::string item;
  while (in >> item) {
    std::size_t used = 0;
    try {
      out.push_back(std::stod(item, &used));
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size()) throw InputError(path, field, "holds '" + item + "', not a number");
  }
  return out;
}

std::optional<StoredMatrix> xmlMatrix(const std::string& path, const std::string& text, const std::string& name, int max_rows, int max_cols) {
  std::size_t at = text.find("<" + name);
  while (at != std::string::npos && text.size() > at + name.size() + 1 && text[at + name.size() + 1] != '>' && text[at + name.size() + 1] != ' ')
    at = text.find("<" + name, at + 1);
  if (at == std::string::npos) return std::nullopt;
  const std::size_t end = text.find("</" + name + ">", at);
  if (end == std::string::npos) throw InputError(path, name, "is not closed");
  const std::string block = text.substr(at, end - at);
  const auto rows = xmlNumber(path, block, "rows"), cols = xmlNumber(path, block, "cols");
  const std::size_t open = block.find("<data>"), close = block.find("</data>");
  if (!rows || !cols || open == std::string::npos || close == std::string::npos || close < open)
    throw InputError(path, name, "must be an opencv-matrix with rows, cols and data");
  return checkedMatrix(path, name, *rows, *cols, xmlNumbers(path, name + ".data", block.substr(open + 6, close - open - 6)), max_rows, max_cols);
}

std::optional<StoredMatrix> yamlMatrix(const std::string& path, const YAML::Node& root, const std::string& name, int max_rows, int max_cols) {
  const YAML::Node node = root[name];
  if (!node) return std::nullopt;
  if (!node.IsMap() || !node["rows"] || !node["cols"] || !node["data"] || !node["data"].IsSequence())
    throw InputError(path, name, "must be an opencv-matrix with rows, cols and data");
  try {
    return checkedMatrix(path, name, node["rows"].as<double>(), node["cols"].as<double>(), node["data"].as<std::vector<double>>(), max_rows, max_cols);
  } catch (const YAML::Exception&) {
    throw InputError(path, name, "rows, cols and data must be numbers");
  }
}

int yamlSize(const std::string& path, const YAML::Node& root, const std::string& name) {
  if (!root[name]) return 0;
  try {
    return root[name].as<int>();
  } catch (const YAML::Exception&) {
    throw InputError(path, name, "is not a whole number");
  }
}

// The camera from its matrices; a missing distortion is none.
CameraModel fromMatrices(const std::string& path, const std::optional<StoredMatrix>& k, const std::optional<StoredMatrix>& d) {
  if (!k) throw InputError(path, "camera_matrix", "is missing");
  if (k->rows != 3 || k->cols != 3) throw InputError(path, "camera_matrix", "must be 3x3");
  CameraModel cam;
  cam.fx = k->data[0], cam.cx = k->data[2], cam.fy = k->data[4], cam.cy = k->data[5];
  if (d) {
    if (d->rows != 1 && d->cols != 1) throw InputError(path, "distortion_coefficients", "must be a vector");
    cam.distortion = d->data;
  }
  return cam;
}

constexpr int kMostCoefficients = 14;  // OpenCV's longest distortion model

CameraModel loadOpenCvXml(const std::string& path, const std::string& text) {
  CameraModel cam = fromMatrices(path, xmlMatrix(path, text, "camera_matrix", 3, 3),
                                 xmlMatrix(path, text, "distortion_coefficients", kMostCoefficients, kMostCoefficients));
  const auto w = xmlNumber(path, text, "image_width"), h = xmlNumber(path, text, "image_height");
  cam.width = w && std::abs(*w) < 1e9 ? int(*w) : 0;
  cam.height = h && std::abs(*h) < 1e9 ? int(*h) : 0;
  return cam;
}

CameraModel loadOpenCvYaml(const std::string& path, std::string text) {
  // OpenCV writes its directive as "%YAML:1.0", which YAML 1.2 readers refuse.
  if (text.rfind("%YAML:", 0) == 0) text.replace(0, 6, "%YAML ");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ParseError(path, e.mark.line + 1, e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(path, "file", e.msg);
  }
  if (!root.IsMap()) throw InputError(path, "file", "is not a mapping of calibration keys");
  CameraModel cam = fromMatrices(path, yamlMatrix(path, root, "camera_matrix", 3, 3),
                                 yamlMatrix(path, root, "distortion_coefficients", kMostCoefficients, kMostCoefficients));
  cam.width = yamlSize(path, root, "image_width");
  cam.height = yamlSize(path, root, "image_height");
  return cam;
}

}  // namespace

CameraModel loadCamera(const std::string& path, int fallback_width, int fallback_height) {
  if (const char* problem = unreadableFileProblem(path)) throw InputError(path, "file", problem);
  const std::string text = readText(path);
  CameraModel cam;
  if (text.find("<camera>") != std::string::npos && text.find("<px>") != std::string::npos)
    cam = loadVispXml(path, text, fallback_width, fallback_height);
  else if (text.find("%YAML") == std::string::npos && text.find("<opencv_storage>") == std::string::npos &&
           text.find("camera_matrix:") != std::string::npos && text.find("data:") != std::string::npos)
    cam = loadRosYaml(path, text);
  else if (text.find("<opencv_storage>") != std::string::npos)
    cam = loadOpenCvXml(path, text);
  else
    cam = loadOpenCvYaml(path, text);
  cam.validate(path);
  return cam;
}

}  // namespace sensable::geometry
