#include "tools/grid_export.h"

#include <cstdint>
#include <cstring>
#include <sstream>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace sensable::tools {
namespace {

// NPY format 1.0: magic, version, a little-endian 16-bit header length, then a Python
// dict literal padded with spaces to a multiple of 64 bytes and ended by a newline.
std::string npy(const maps::GridMap& map) {
  const maps::GridGeometry& g = map.geometry();
  const std::vector<std::string> names = map.layerNames();
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(names.size()) + ", " +
                       std::to_string(g.rows) + ", " + std::to_string(g.cols) + "), }";
  const std::size_t preamble = 10;
  header.append(64 - (preamble + header.size() + 1) % 64, ' ');
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += char(header.size() & 0xff);
  out += char(header.size() >> 8);
  out += header;
  for (const std::string& name : names) {
    const maps::GridMap::Layer& layer = map.layer(name);
    for (int row = 0; row < g.rows; ++row)
      for (int col = 0; col < g.cols; ++col) {
        const float v = layer(row, col);
        char bytes[4];
        std::memcpy(bytes, &v, 4);  // x86 and ARM hosts are little-endian, as '<f4' says
        out.append(bytes, 4);
      }
  }
  return out;
}

std::string csv(const maps::GridMap& map) {
  const maps::GridGeometry& g = map.geometry();
  const std::vector<std::string> names = map.layerNames();
  std::ostringstream out;
  out.precision(9);
  out << "x,y";
  for (const std::string& name : names) out << ',' << name;
  out << '\n';
  for (int row = 0; row < g.rows; ++row)
    for (int col = 0; col < g.cols; ++col) {
      const Eigen::Vector2d c = g.centre({row, col});
      out << c.x() << ',' << c.y();
      for (const std::string& name : names) out << ',' << map.layer(name)(row, col);
      out << '\n';
    }
  return out.str();
}

bool endsWith(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

}  // namespace

void writeGridLayers(const maps::GridMap& map, const std::string& path) {
  if (endsWith(path, ".npy")) {
    std::string names;
    for (const std::string& name : map.layerNames()) names += name + "\n";
    if (!writeFileAtomically(path + ".txt", names) || !writeFileAtomically(path, npy(map)))
      throw InputError(path, "grids", "cannot be written");
  } else if (endsWith(path, ".csv")) {
    if (!writeFileAtomically(path, csv(map))) throw InputError(path, "grids", "cannot be written");
  } else {
    throw InputError(path, "grids", "expected a .npy or .csv file name");
  }
}

}  // namespace sensable::tools
