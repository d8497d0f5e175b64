#pragma once
// Temporary files for loader tests, and the bundled visp-images-data models.
#include <cstdint>
#include <string>
#include <vector>

namespace sensable::test {

// A fresh directory under the system temporary directory, per test process.
std::string tempDir();
// Writes `bytes` to tempDir()/name and returns the path.
std::string writeFile(const std::string& name, const std::string& bytes);
std::string readFile(const std::string& path);
std::string base64(const std::vector<std::uint8_t>& bytes);

// visp-images-data's mbt directory (cube.cao, cube.wrl, cube_and_cylinder.*).
std::string vispModel(const std::string& name);

}  // namespace sensable::test
