#include "engine/image/pixel_format.h"

#include <algorithm>
#include <array>
#include <cctype>

#include "engine/core/error.h"

namespace sensable::image {
namespace {

struct FormatName {
  PixelFormat format;
  std::string_view name;
};
constexpr std::array<FormatName, 10> kNames = {{
    {PixelFormat::Gray8, "gray8"},
    {PixelFormat::Gray8, "gray"},
    {PixelFormat::RGB8, "rgb8"},
    {PixelFormat::BGR8, "bgr8"},
    {PixelFormat::UYVY, "uyvy"},
    {PixelFormat::YUYV, "yuyv"},
    {PixelFormat::UYYVYY, "uyyvyy"},
    {PixelFormat::UYYVYY, "yuv411"},
    {PixelFormat::I420, "i420"},
    {PixelFormat::NV12, "nv12"},
}};

}  // namespace

std::string_view formatName(PixelFormat format) {
  for (const auto& n : kNames)
    if (n.format == format) return n.name;
  return "unknown";
}

std::vector<std::string> pixelFormatNames() {
  std::vector<std::string> names;
  for (const auto& n : kNames) names.emplace_back(n.name);
  return names;
}

PixelFormat parsePixelFormat(std::string_view name, std::string_view source) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const auto& n : kNames)
    if (n.name == lower) return n.format;
  std::string known;
  for (const auto& n : kNames) known += (known.empty() ? "" : ", ") + std::string(n.name);
  throw InputError(source, "format", "unknown pixel format '" + std::string(name) + "' (expected one of " + known + ")");
}

std::size_t frameBytes(PixelFormat format, int width, int height) {
  if (width <= 0 || height <= 0)
    throw InputError("frame", "size", "width and height must be positive, got " + std::to_string(width) + "x" +
                                          std::to_string(height));
  const auto pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const std::string fmt(formatName(format));
  switch (format) {
    case PixelFormat::Gray8: return pixels;
    case PixelFormat::RGB8:
    case PixelFormat::BGR8: return pixels * 3;
    case PixelFormat::UYVY:
    case PixelFormat::YUYV:
      if (width % 2) throw InputError("frame", "width", fmt + " needs an even width, got " + std::to_string(width));
      return pixels * 2;
    case PixelFormat::UYYVYY:
      if (width % 4)
        throw InputError("frame", "width", fmt + " needs a width divisible by 4, got " + std::to_string(width));
      return pixels * 3 / 2;
    case PixelFormat::I420:
    case PixelFormat::NV12:
      if (width % 2 || height % 2)
        throw InputError("frame", "size", fmt + " needs even width and height, got " + std::to_string(width) + "x" +
                                              std::to_string(height));
      return pixels * 3 / 2;
  }
  throw InputError("frame", "format", "unknown pixel format");
}

}  // namespace sensable::image
