#pragma once
// Where `sensable track` reads its frames: image files (a printf pattern or a glob),
// a video file (OpenCV's decoders), or a raw stream of camera frames in any front-end
// pixel format (YUV 4:2:2, 4:1:1, I420, NV12, ...), one frame after another.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/image/pixel_format.h"

namespace sensable::tools {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame's bytes in format(), or false at the end of the sequence.
  virtual bool next(std::vector<std::uint8_t>& frame) = 0;
  // Where the last frame came from, for messages.
  virtual std::string where() const = 0;
  int width() const { return width_; }
  int height() const { return height_; }
  image::PixelFormat format() const { return format_; }
  // The frame as 8-bit gray for overlays.
  static std::vector<std::uint8_t> grayOf(const std::vector<std::uint8_t>& frame, image::PixelFormat format, int width, int height);

 protected:
  int width_ = 0, height_ = 0;
  image::PixelFormat format_ = image::PixelFormat::Gray8;
};

std::unique_ptr<FrameSource> openImages(const std::string& pattern, int first);
std::unique_ptr<FrameSource> openVideo(const std::string& path);
std::unique_ptr<FrameSource> openRawStream(const std::string& path, image::PixelFormat format, int width, int height);

}  // namespace sensable::tools
