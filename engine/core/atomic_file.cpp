#include "engine/core/atomic_file.h"

#include <unistd.h>

#include <fstream>
#include <string>
#include <system_error>

namespace sensable {

bool writeFileAtomically(const std::filesystem::path& path, std::string_view data) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  const std::filesystem::path tmp = path.string() + "." + std::to_string(::getpid()) + ".tmp";
  bool written = false;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    written = out && out.write(data.data(), std::streamsize(data.size())) && out.flush();
  }
  if (written) std::filesystem::rename(tmp, path, ec);
  if (!written || ec) {
    std::filesystem::remove(tmp, ec);
    return false;
  }
  return true;
}

}  // namespace sensable
