#include "bench/init_bench.h"

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <malloc.h>

#include <cstdio>
#include <map>
#include <regex>

#include "bench/bench_util.h"
#include "engine/core/error.h"
#include "engine/gpu/context.h"
#include "engine/graph/frame_graph.h"
#include "bench/init_trials.h"
#include "bench/sift_quality.h"
#include "engine/init/sift.h"

namespace sensable::bench {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

constexpr const char* kCubeFrame = "/usr/share/visp-images-data/ViSP-images/mbt/cube/image0000.pgm";
constexpr const char* kKlimt = "/usr/share/visp-images-data/ViSP-images/Klimt/Klimt.pgm";

nlohmann::json benchSift(gpu::Context& context, const InitBenchOptions& o, const cv::Mat& source, int w, int h) {
  cv::Mat gray;
  cv::resize(source, gray, {w, h}, 0, 0, cv::INTER_AREA);
  init::SiftOptions options;
  options.upsample = o.upsample;
  init::Sift sift(context, w, h, options);
  // The same parameters; cv::SIFT always doubles the image first, so ours does too
  // unless --no-upsample (then OpenCV still doubles: the comparison is marked).
  const cv::Ptr<cv::SIFT> reference = cv::SIFT::create(0, 3, 0.04, 10, 1.6);
  const std::span<const std::uint8_t> bytes(gray.data, gray.total());
  std::size_t ours_count = 0, cv_count = 0;
  auto runOpenCV = [&] {
    std::vector<cv::KeyPoint> keys;
    cv::Mat desc;
    reference->detectAndCompute(gray, cv::noArray(), keys, desc);
    cv_count = keys.size();
  };
  sift.setGpuTimestamps(false);
  for (int i = 0; i < 2; ++i) sift.detect(bytes), runOpenCV();  // warm-up: pipelines, caches
  std::vector<double> ours, theirs, ratios;
  const auto timeOurs = [&] {
    const auto t0 = Clock::now();
    ours_count = sift.detect(bytes).keypoints.size();
    ours.push_back(msSince(t0));
  };
  const auto timeOpenCV = [&] {
    const auto t0 = Clock::now();
    runOpenCV();
    theirs.push_back(msSince(t0));
  };
  for (int i = 0; i < o.runs; ++i) {
    if (i % 2 == 0) timeOurs(), timeOpenCV();
    else timeOpenCV(), timeOurs();  // alternate which goes first, so that neither always meets a warm cache
    ratios.push_back(ours.back() / theirs.back());
  }
  // The per-pass breakdown from separate runs with timestamps (which cost time on lavapipe).
  sift.setGpuTimestamps(true);
  std::map<std::string, std::vector<double>> pass_ms;
  std::vector<double> host_ms;
  for (int i = 0; i < std::max(5, o.runs / 2); ++i) {
    const auto t0 = Clock::now();
    sift.detect(bytes);
    const double wall = msSince(t0);
    const graph::FrameTimings& t = sift.timings();
    for (const graph::PassTiming& p : t.passes) pass_ms[p.name].push_back(p.gpu_ms);
    host_ms.push_back(wall - t.gpu_total_ms);
  }
  nlohmann::json c;
  c["width"] = w, c["height"] = h, c["octaves"] = sift.octaves();
  c["keypoints"] = ours_count, c["opencv_keypoints"] = cv_count;
  c["ours_ms"] = median(ours), c["opencv_ms"] = median(theirs), c["ratio"] = median(ratios);
  std::printf("== %dx%d, %d octaves%s: %zu keypoints (OpenCV %zu) ==\n", w, h, sift.octaves(),
              o.upsample ? " from a doubled image" : " from the image itself (OpenCV still doubles it)", ours_count, cv_count);
  c["upsampled"] = o.upsample;
  std::printf("  %-34s %10s\n", "subtask (GPU timestamps)", "median ms");
  const std::pair<const char*, const char*> rows[] = {{"sift_reset_counters", "reset counters"},
                                                      {"sift_pyramid", "build Gaussian and DoG pyramids"},
                                                      {"sift_extrema", "extrema (26-neighbour test)"},
                                                      {"sift_refine", "refinement, contrast and edge tests"},
                                                      {"sift_orientation", "feature orientations"},
                                                      {"sift_descriptors", "feature descriptors"}};
  for (const auto& [pass, label] : rows) {
    const double ms = median(pass_ms[pass]);
    std::printf("  %-34s %10.2f\n", label, ms);
    c["passes_ms"][pass] = ms;
  }
  std::printf("  %-34s %10.2f\n", "upload, submit, read back, sort", median(host_ms));
  c["host_ms"] = median(host_ms);
  std::printf("  %-34s %10.2f   (no timestamps)\n", "total, ours", median(ours));
  std::printf("  %-34s %10.2f   (%d threads)\n", "total, cv::SIFT", median(theirs), cv::getNumThreads());
  std::printf("  ours / OpenCV: %.2f (median of per-run ratios over %d alternating runs)\n\n", median(ratios), o.runs);
  return c;
}

// Random-pose initialisation of one scene object (see init_trials.h): success rate,
// errors and the time of a whole initialisation.
nlohmann::json benchTrials(gpu::Context& context, const InitBenchOptions& o, const char* label, InitTrialOptions t) {
  t.trials = o.trials;
  if (o.views > 0) t.init.views.views = o.views;
  t.init.cache_dir = "off";  // every run pays for its views: their time is reported apart
  const auto t0 = Clock::now();
  const InitTrials r = runInitTrials(context, t);
  const double total_s = msSince(t0) / 1000;
  std::vector<double> ms, sift, match, pose, t_mm, r_deg;
  std::map<std::string, int> reasons;
  for (const InitTrial& x : r.trials) {
    ms.push_back(x.ms), sift.push_back(x.result.sift_ms), match.push_back(x.result.match_ms), pose.push_back(x.result.pose_ms);
    if (x.ok) t_mm.push_back(x.translation_error_mm / x.distance_m), r_deg.push_back(x.rotation_error_deg);
    else reasons[std::regex_replace(x.result.why, std::regex("[0-9]+(\\.[0-9]+)?"), "N")]++;  // grouped by wording
  }
  const double rate = 100.0 * r.correct() / double(r.trials.size());
  std::printf("== initialisation: %s, %d random cameras, %d views, ratio test %.2f ==\n", label, int(r.trials.size()), t.init.views.views,
              t.init.match.ratio);
  std::printf("  correct (within %.0f cm per m and %.0f deg): %d (%.0f %%); reported wrong: %d; refused: %d\n", t.success_cm_per_m,
              t.success_deg, r.correct(), rate, r.reported() - r.correct(), int(r.trials.size()) - r.reported());
  std::printf("  error of reported poses: median %.2f mm per m, %.3f deg; max %.2f mm per m, %.3f deg\n", median(t_mm), median(r_deg),
              t_mm.empty() ? 0 : *std::max_element(t_mm.begin(), t_mm.end()), r_deg.empty() ? 0 : *std::max_element(r_deg.begin(), r_deg.end()));
  std::printf("  per initialisation, median ms: SIFT %.1f, matching %.1f, pose and verification %.1f, total %.1f (%.2f Hz)\n",
              median(sift), median(match), median(pose), median(ms), 1000 / median(ms));
  for (const auto& [why, n] : reasons) std::printf("  refused %d x: %s\n", n, why.c_str());
  std::printf("  (%.1f s with the %d views' rendering and SIFT)\n\n", total_s, t.init.views.views);
  nlohmann::json c;
  c["object"] = label, c["trials"] = r.trials.size(), c["views"] = t.init.views.views, c["ratio"] = t.init.match.ratio;
  c["correct"] = r.correct(), c["reported_wrong"] = r.reported() - r.correct(), c["success_percent"] = rate;
  c["median_error_mm_per_m"] = median(t_mm), c["median_error_deg"] = median(r_deg);
  c["median_ms"] = {{"sift", median(sift)}, {"match", median(match)}, {"pose_and_verify", median(pose)}, {"total", median(ms)}};
  c["hz"] = 1000 / median(ms);
  c["refused"] = nlohmann::json::array();  // each refusal's reason as given, in trial order
  for (const InitTrial& x : r.trials)
    if (!x.ok) c["refused"].push_back(x.result.why);
  return c;
}

}  // namespace

int runInitBench(const InitBenchOptions& o) {
  // cv::SIFT allocates its pyramids afresh on every call. Whether glibc hands back
  // pages it already has or maps new ones (each a page fault, slow on this VM) depends
  // on the process's allocation history, which made OpenCV's time swing fourfold once
  // the GPU driver had run. Fixed thresholds keep freed memory for reuse: OpenCV's best case.
  mallopt(M_MMAP_THRESHOLD, 512 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  if (o.runs < 3) throw InputError("bench init", "--runs", "must be at least 3");
  const std::string path = o.image.empty() ? kCubeFrame : o.image;
  const cv::Mat source = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (source.empty()) throw InputError(path, "--image", "cannot be read as an image" + std::string(o.image.empty() ? " (apt install visp-images-data)" : ""));
  gpu::ContextOptions context_options;
  context_options.device = o.device;
  gpu::Context context(context_options);
  std::printf("%s\nOpenCV %s, %d threads; image %s\n\n", machineLine(context.deviceInfo().name, context.deviceInfo().driver).c_str(),
              CV_VERSION, cv::getNumThreads(), path.c_str());
  nlohmann::json json;
  json["machine"] = machineJson(context.deviceInfo().name, context.deviceInfo().driver);
  json["opencv_version"] = CV_VERSION;
  json["opencv_threads"] = cv::getNumThreads();
  json["image"] = path;
  for (const auto& [w, h] : o.sizes) json["sift"].push_back(benchSift(context, o, source, w, h));
  // Detector and descriptor quality on Oxford-style pairs made from a real painting.
  const cv::Mat klimt = cv::imread(kKlimt, cv::IMREAD_GRAYSCALE);
  if (!klimt.empty()) {
    std::printf("== SIFT quality on homography pairs of %s (%dx%d) ==\n", kKlimt, klimt.cols, klimt.rows);
    std::printf("  %-18s %22s %22s\n", "pair", "repeatability ours/cv", "matching score ours/cv");
    for (const PairScores& p : scoreSiftPairs(context, oxfordPairs(klimt))) {
      std::printf("  %-18s %10.3f / %-10.3f %10.3f / %-10.3f\n", p.name.c_str(), p.ours.repeatability, p.opencv.repeatability,
                  p.ours.matching_score, p.opencv.matching_score);
      json["sift_quality"].push_back({{"pair", p.name}, {"repeatability", p.ours.repeatability},
                                      {"opencv_repeatability", p.opencv.repeatability}, {"matching_score", p.ours.matching_score},
                                      {"opencv_matching_score", p.opencv.matching_score}});
    }
    std::printf("\n");
  }
  if (o.trials > 0) {
    json["initialisation"].push_back(benchTrials(context, o, "brick stairs", stairsTrials()));
    json["initialisation"].push_back(benchTrials(context, o, "printed box in clutter", boxTrials()));
  }
  std::printf("thesis Table 6.2 (SiftGPU, 8800GTX, 508 features): DoG pyramid 14 ms, detection 6, feature list 22, orientations 8,\n"
              "  download keypoints 1, download descriptors 21, misc 9: total 81 ms\n");
  json["thesis_table_6_2_ms"] = {{"dog_pyramid", 14}, {"keypoint_detection", 6}, {"feature_list", 22}, {"orientations", 8},
                                 {"download_keypoints", 1}, {"download_descriptors", 21}, {"misc", 9}, {"total", 81}};
  writeJson(json, o.json_path);
  return 0;
}

}  // namespace sensable::bench
