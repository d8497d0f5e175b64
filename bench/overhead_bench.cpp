#include "bench/overhead_bench.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <map>

#include "bench/bench_util.h"
#include "bench/overhead_scene.h"
#include "engine/gpu/context.h"
#include "engine/graph/frame_graph.h"
#include "engine/perception/overhead_segmenter.h"

namespace sensable::bench {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// OpenCV's pipeline from the same UYVY frame: unpack to (Y, U, V), then per class
// inRange, opening, closing and connectedComponentsWithStats.
struct OpenCvTimes {
  double unpack = 0, in_range = 0, morphology = 0, components = 0;
  double total() const { return unpack + in_range + morphology + components; }
};

OpenCvTimes openCvPipeline(const OverheadFrame& f, const std::vector<perception::ColourClass>& classes, int open, int close,
                           int& blobs) {
  OpenCvTimes t;
  auto start = Clock::now();
  // UYVY as two channels (U|V, Y) per pixel; cv::cvtColor has no YUV 4:2:2 to 4:4:4.
  // The leanest unpacking OpenCV has: split off Y, read the chroma plane as (U, V)
  // pairs at half width, widen it by nearest neighbour, and interleave Y, U, V.
  const cv::Mat packed(f.height, f.width, CV_8UC2, const_cast<std::uint8_t*>(f.uyvy.data()));
  cv::Mat planes[2], uv, yuv(f.height, f.width, CV_8UC3);
  cv::split(packed, planes);  // planes[0]: U V U V ..., planes[1]: Y
  cv::resize(cv::Mat(f.height, f.width / 2, CV_8UC2, planes[0].data), uv, {f.width, f.height}, 0, 0, cv::INTER_NEAREST);
  const cv::Mat sources[2] = {planes[1], uv};
  const int from_to[6] = {0, 0, 1, 1, 2, 2};  // Y, then U and V
  cv::mixChannels(sources, 2, &yuv, 1, from_to, 3);
  t.unpack = msSince(start);
  const cv::Mat open_kernel = cv::getStructuringElement(cv::MORPH_RECT, {2 * open + 1, 2 * open + 1});
  const cv::Mat close_kernel = cv::getStructuringElement(cv::MORPH_RECT, {2 * close + 1, 2 * close + 1});
  blobs = 0;
  for (const perception::ColourClass& c : classes) {
    cv::Mat mask, labels, stats, centroids;
    start = Clock::now();
    cv::inRange(yuv, cv::Scalar(c.low[0], c.low[1], c.low[2]), cv::Scalar(c.high[0], c.high[1], c.high[2]), mask);
    t.in_range += msSince(start);
    start = Clock::now();
    if (open > 0) cv::morphologyEx(mask, mask, cv::MORPH_OPEN, open_kernel);
    if (close > 0) cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, close_kernel);
    t.morphology += msSince(start);
    start = Clock::now();
    blobs += cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S) - 1;
    t.components += msSince(start);
  }
  return t;
}

}  // namespace

int runOverheadBench(const OverheadBenchOptions& o) {
  if (o.cv_threads > 0) cv::setNumThreads(o.cv_threads);
  gpu::ContextOptions context_options;
  context_options.device = o.device;
  gpu::Context context(context_options);
  const std::vector<perception::ColourClass> classes = syntheticMarkerClasses();
  std::printf("%s\noverhead camera: %zu colour classes, opening %d, closing %d; %d frames per size; OpenCV threads %d\n\n",
              machineLine(context.deviceInfo().name, context.deviceInfo().driver).c_str(), classes.size(), o.open_radius, o.close_radius,
              o.frames, cv::getNumThreads());
  nlohmann::json report;
  report["machine"] = machineJson(context.deviceInfo().name, context.deviceInfo().driver);
  for (const auto& [width, height] : o.sizes) {
    const OverheadFrame frame = syntheticOverheadFrame(width, height, 3);
    perception::OverheadSegmenter segmenter(context, {width, height, classes, o.open_radius, o.close_radius});
    std::vector<double> gpu_wall, blob_ms, ours_total, cv_total, cv_unpack, cv_range, cv_morph, cv_cc;
    std::map<std::string, std::vector<double>> passes;
    int our_blobs = 0, cv_blobs = 0;
    for (int i = -3; i < o.frames; ++i) {
      // Alternate frames with and without per-pass timestamps: the timed ones give the
      // pass table, the others the wall time a robot sees.
      const bool profiled = i >= 0 && i % 2 == 1;
      segmenter.setGpuTimestamps(profiled);
      double gpu = 0, blobs = 0;
      const auto runOurs = [&] {
        auto start = Clock::now();
        const perception::MaskView masks = segmenter.segment(frame.uyvy);
        gpu = msSince(start);
        start = Clock::now();
        our_blobs = 0;
        for (std::size_t k = 0; k < classes.size(); ++k) our_blobs += int(perception::findBlobs(masks, std::uint8_t(1u << k)).size());
        blobs = msSince(start);
      };
      OpenCvTimes cv;
      const auto runOpenCV = [&] { cv = openCvPipeline(frame, classes, o.open_radius, o.close_radius, cv_blobs); };
      if (i % 2 == 0) runOurs(), runOpenCV();
      else runOpenCV(), runOurs();  // alternate which goes first, so that neither always meets a warm cache
      if (i < 0) continue;
      if (profiled) {
        for (const auto& p : segmenter.timings().passes) passes[p.name].push_back(p.gpu_ms);
        continue;
      }
      gpu_wall.push_back(gpu), blob_ms.push_back(blobs), ours_total.push_back(gpu + blobs);
      cv_total.push_back(cv.total()), cv_unpack.push_back(cv.unpack), cv_range.push_back(cv.in_range);
      cv_morph.push_back(cv.morphology), cv_cc.push_back(cv.components);
    }
    const double ours = median(ours_total), theirs = median(cv_total);
    std::printf("%dx%d: ours %.2f ms (%.0f fps) = GPU segmentation %.2f ms (wall, upload and readback included) + CPU blobs %.2f ms\n",
                width, height, ours, 1000 / ours, median(gpu_wall), median(blob_ms));
    std::printf("%*s OpenCV %.2f ms = unpack %.2f + inRange %.2f + morphology %.2f + components %.2f; ours / OpenCV %.2f\n", 0, "",
                theirs, median(cv_unpack), median(cv_range), median(cv_morph), median(cv_cc), ours / theirs);
    std::printf("  blobs: ours %d, OpenCV %d\n", our_blobs, cv_blobs);
    std::printf("  %-22s %10s\n", "GPU pass", "median ms");
    nlohmann::json pass_json;
    for (const auto& [name, times] : passes) {
      std::printf("  %-22s %10.3f\n", name.c_str(), median(times));
      pass_json[name] = median(times);
    }
    std::printf("\n");
    report["sizes"].push_back({{"width", width},
                               {"height", height},
                               {"ours_ms_median", ours},
                               {"ours_fps", 1000 / ours},
                               {"gpu_segmentation_wall_ms_median", median(gpu_wall)},
                               {"cpu_blobs_ms_median", median(blob_ms)},
                               {"opencv_ms_median", theirs},
                               {"opencv_parts_ms", {{"unpack", median(cv_unpack)}, {"in_range", median(cv_range)},
                                                    {"morphology", median(cv_morph)}, {"components", median(cv_cc)}}},
                               {"ratio_to_opencv", ours / theirs},
                               {"gpu_passes_ms_median", pass_json},
                               {"blobs", {{"ours", our_blobs}, {"opencv", cv_blobs}}}});
  }
  std::printf("Targets (issue 23): at least 40 fps at 1024x768, and at most 1.0x OpenCV's time.\n");
  writeJson(report, o.json_path);
  return 0;
}

}  // namespace sensable::bench
