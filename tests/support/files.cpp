#include "tests/support/files.h"

#include "engine/core/base64.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sensable::test {

std::string tempDir() {
  static const std::string dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("sensable_tests_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}

std::string writeFile(const std::string& name, const std::string& bytes) {
  const std::string path = (std::filesystem::path(tempDir()) / name).string();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string base64(const std::vector<std::uint8_t>& bytes) { return sensable::base64(bytes.data(), bytes.size()); }

std::string vispModel(const std::string& name) {
  const std::string path = "/usr/share/visp-images-data/ViSP-images/mbt/" + name;
  if (!std::filesystem::exists(path)) throw std::runtime_error("missing " + path + " (apt install visp-images-data)");
  return path;
}

}  // namespace sensable::test
