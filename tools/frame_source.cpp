#include "tools/frame_source.h"

#include <glob.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/core/file_exists.h"
#include "engine/core/error.h"
#include "engine/core/file_pattern.h"

namespace sensable::tools {
namespace {

namespace fs = std::filesystem;

class ImageFiles : public FrameSource {
 public:
  ImageFiles(const std::string& pattern, int first) {
    if (pattern.find('%') != std::string::npos) {
      for (int i = first;; ++i) {
        std::string name = patternFile(pattern, i);
        if (!fileExists(name)) break;
        files_.push_back(std::move(name));
      }
    } else {
      glob_t g{};
      if (::glob(pattern.c_str(), 0, nullptr, &g) == 0)
        for (std::size_t i = 0; i < g.gl_pathc; ++i) files_.emplace_back(g.gl_pathv[i]);
      globfree(&g);
      std::sort(files_.begin(), files_.end());
    }
    if (files_.empty()) throw InputError("--images", pattern, "matches no file");
    const cv::Mat first_image = read(0);
    width_ = first_image.cols, height_ = first_image.rows;
  }
  bool next(std::vector<std::uint8_t>& frame) override {
    if (index_ >= files_.size()) return false;
    const cv::Mat gray = read(index_++);
    if (gray.cols != width_ || gray.rows != height_) throw InputError(where(), "frame", "changes size within the sequence");
    const cv::Mat packed = gray.isContinuous() ? gray : gray.clone();
    frame.assign(packed.data, packed.data + packed.total());
    return true;
  }
  std::string where() const override { return files_[index_ == 0 ? 0 : index_ - 1]; }

 private:
  cv::Mat read(std::size_t i) const {
    const cv::Mat gray = cv::imread(files_[i], cv::IMREAD_GRAYSCALE);
    if (gray.empty()) throw InputError(files_[i], "frame", "cannot be read as an image");
    return gray;
  }
  std::vector<std::string> files_;
  std::size_t index_ = 0;
};

class VideoFile : public FrameSource {
 public:
  explicit VideoFile(const std::string& path) : path_(path) {
    if (!fileExists(path)) throw InputError(path, "--video", "does not exist");
    if (!capture_.open(path) || !capture_.isOpened()) throw InputError(path, "--video", "cannot be decoded");
    width_ = int(capture_.get(cv::CAP_PROP_FRAME_WIDTH));
    height_ = int(capture_.get(cv::CAP_PROP_FRAME_HEIGHT));
    if (width_ <= 0 || height_ <= 0) throw InputError(path, "--video", "reports no frame size");
  }
  bool next(std::vector<std::uint8_t>& frame) override {
    cv::Mat bgr, gray;
    if (!capture_.read(bgr) || bgr.empty()) return false;
    ++index_;
    if (bgr.channels() == 1) gray = bgr;
    else cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    if (gray.cols != width_ || gray.rows != height_) throw InputError(where(), "frame", "does not have the video's size");
    const cv::Mat packed = gray.isContinuous() ? gray : gray.clone();
    frame.assign(packed.data, packed.data + packed.total());
    return true;
  }
  std::string where() const override { return path_ + " frame " + std::to_string(index_ - 1); }

 private:
  std::string path_;
  cv::VideoCapture capture_;
  int index_ = 0;
};

class RawStream : public FrameSource {
 public:
  RawStream(const std::string& path, image::PixelFormat format, int width, int height) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw InputError(path, "--yuv", "cannot be opened");
    width_ = width, height_ = height, format_ = format;
    bytes_ = image::frameBytes(format, width, height);  // checks the size suits the format
    const auto size = fs::file_size(path);
    if (size == 0 || size % bytes_ != 0)
      throw InputError(path, "--yuv", "holds " + std::to_string(size) + " bytes, not a whole number of " + std::to_string(bytes_) +
                                          "-byte " + std::string(image::formatName(format)) + " frames");
  }
  bool next(std::vector<std::uint8_t>& frame) override {
    frame.resize(bytes_);
    if (!in_.read(reinterpret_cast<char*>(frame.data()), std::streamsize(bytes_))) return false;
    ++index_;
    return true;
  }
  std::string where() const override { return path_ + " frame " + std::to_string(index_ - 1); }

 private:
  std::string path_;
  std::ifstream in_;
  std::size_t bytes_ = 0;
  int index_ = 0;
};

}  // namespace

std::vector<std::uint8_t> FrameSource::grayOf(const std::vector<std::uint8_t>& frame, image::PixelFormat format, int width, int height) {
  using image::PixelFormat;
  const std::size_t pixels = std::size_t(width) * std::size_t(height);
  switch (format) {
    case PixelFormat::Gray8:
    case PixelFormat::I420:
    case PixelFormat::NV12: return {frame.begin(), frame.begin() + std::ptrdiff_t(pixels)};  // the luma plane
    case PixelFormat::UYVY:
    case PixelFormat::YUYV: {
      std::vector<std::uint8_t> out(pixels);
      const std::size_t offset = format == PixelFormat::UYVY ? 1 : 0;
      for (std::size_t i = 0; i < pixels; ++i) out[i] = frame[2 * i + offset];
      return out;
    }
    case PixelFormat::UYYVYY: {  // U Y0 Y1 V Y2 Y3
      std::vector<std::uint8_t> out(pixels);
      static const int luma[4] = {1, 2, 4, 5};
      for (std::size_t i = 0; i < pixels; ++i) out[i] = frame[i / 4 * 6 + std::size_t(luma[i % 4])];
      return out;
    }
    case PixelFormat::RGB8:
    case PixelFormat::BGR8: {
      cv::Mat gray;
      cv::cvtColor(cv::Mat(height, width, CV_8UC3, const_cast<std::uint8_t*>(frame.data())), gray,
                   format == PixelFormat::RGB8 ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
      return {gray.data, gray.data + gray.total()};
    }
  }
  throw Error("grayOf: unknown pixel format");
}

std::unique_ptr<FrameSource> openImages(const std::string& pattern, int first) { return std::make_unique<ImageFiles>(pattern, first); }
std::unique_ptr<FrameSource> openVideo(const std::string& path) { return std::make_unique<VideoFile>(path); }
std::unique_ptr<FrameSource> openRawStream(const std::string& path, image::PixelFormat format, int width, int height) {
  return std::make_unique<RawStream>(path, format, width, height);
}

}  // namespace sensable::tools
