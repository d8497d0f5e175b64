#pragma once
// Base64 (RFC 4648, with padding), for data URIs in the files Sensable writes.
#include <cstddef>
#include <string>

namespace sensable {

std::string base64(const void* data, std::size_t size);

}  // namespace sensable
