#pragma once
// Where Sensable keeps what it can rebuild (pipeline caches, rendered sequences,
// model-view features): $SENSABLE_CACHE_DIR, else $XDG_CACHE_HOME/sensable, else
// ~/.cache/sensable, else a directory under the system temporary directory.
#include <filesystem>

namespace sensable {

std::filesystem::path cacheRoot();

}  // namespace sensable
