#pragma once
// Writing a whole file so that no reader ever sees part of it: the data goes to a
// temporary beside the target (named by the process, so concurrent writers do not
// meet) and is renamed into place. Used for caches, reports and exported models.
#include <filesystem>
#include <string_view>

namespace sensable {

// Creates missing parent directories. Returns false, leaving no temporary behind,
// when the file cannot be written; the target is then as it was.
bool writeFileAtomically(const std::filesystem::path& path, std::string_view data);

}  // namespace sensable
