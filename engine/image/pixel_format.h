#pragma once
// Camera pixel formats the front end accepts, with their memory layout.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace sensable::image {

// Values match the FORMAT specialization constant of compute_shaders/yuv_convert.comp.
enum class PixelFormat {
  Gray8 = 0,
  RGB8 = 1,
  BGR8 = 2,
  UYVY = 3,    // packed 4:2:2, U Y0 V Y1
  YUYV = 4,    // packed 4:2:2, Y0 U Y1 V
  UYYVYY = 5,  // IIDC 4:1:1, U Y0 Y1 V Y2 Y3
  I420 = 6,    // planar 4:2:0: Y, then U, then V
  NV12 = 7,    // semi-planar 4:2:0: Y, then interleaved U V
};

std::string_view formatName(PixelFormat format);
// Accepts the names above, case-insensitively ("uyvy", "i420", "yuv411" for UYYVYY...).
// Throws InputError naming `source` and listing the accepted names.
PixelFormat parsePixelFormat(std::string_view name, std::string_view source = "pixel format");
std::vector<std::string> pixelFormatNames();

// Bytes of one frame; throws InputError when the size does not suit the format (odd
// widths for 4:2:2, width not a multiple of 4 for 4:1:1, odd sizes for 4:2:0).
std::size_t frameBytes(PixelFormat format, int width, int height);

}  // namespace sensable::image
