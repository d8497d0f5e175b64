#include "bench/frontend_bench.h"

#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "bench/bench_util.h"
#include "engine/core/error.h"
#include "engine/gpu/context.h"
#include "engine/graph/frame_graph.h"
#include "engine/image/frontend.h"
#include "engine/image/undistort_map.h"

namespace sensable::bench {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// A dense, high-contrast texture: the front end's worst case (many edge pixels).
cv::Mat texturedScene(int w, int h) {
  cv::RNG rng(1234);
  cv::Mat img(h, w, CV_8UC3);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.5);
  for (int i = 0; i < 400; ++i) {
    const cv::Point c(rng.uniform(0, w), rng.uniform(0, h));
    const cv::Scalar colour(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256));
    switch (i % 4) {
      case 0: cv::circle(img, c, rng.uniform(3, w / 12), colour, rng.uniform(-1, 3), cv::LINE_AA); break;
      case 1: cv::rectangle(img, c, c + cv::Point(rng.uniform(4, w / 10), rng.uniform(4, h / 10)), colour, -1); break;
      case 2: cv::line(img, c, {rng.uniform(0, w), rng.uniform(0, h)}, colour, rng.uniform(1, 3), cv::LINE_AA); break;
      default: cv::putText(img, "Sensable", c, cv::FONT_HERSHEY_SIMPLEX, rng.uniform(0.3, 1.5), colour, 1, cv::LINE_AA);
    }
  }
  return img;
}

cv::Mat realScene(const std::string& cube_dir, int w, int h) {
  const std::string path = cube_dir + "/image0000.pgm";
  cv::Mat gray = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (gray.empty()) throw InputError(path, "file", "cannot be read (apt install visp-images-data)");
  cv::Mat resized, bgr;
  cv::resize(gray, resized, cv::Size(w, h), 0, 0, cv::INTER_LINEAR);
  cv::cvtColor(resized, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

// A typical wide-angle lens; the same model goes to both pipelines.
geometry::CameraModel benchCamera(int w, int h) {
  return geometry::CameraModel{w, h, 0.9 * w, 0.9 * w, w / 2.0 - 0.5, h / 2.0 - 0.5, {-0.28, 0.09, 0.001, -0.0005, 0.0}};
}

struct Frame {
  std::vector<std::uint8_t> bytes;
  int cv_to_gray = 0;  // cv::COLOR_YUV2GRAY_* or COLOR_BGR2GRAY...
  cv::Mat as_mat;
};

Frame encode(const cv::Mat& bgr, image::PixelFormat format) {
  Frame f;
  cv::Mat out;
  switch (format) {
    case image::PixelFormat::I420:
      cv::cvtColor(bgr, out, cv::COLOR_BGR2YUV_I420);
      f.cv_to_gray = cv::COLOR_YUV2GRAY_I420;
      break;
    case image::PixelFormat::BGR8:
      out = bgr.clone();
      f.cv_to_gray = cv::COLOR_BGR2GRAY;
      break;
    case image::PixelFormat::Gray8:
      cv::cvtColor(bgr, out, cv::COLOR_BGR2GRAY);
      f.cv_to_gray = -1;
      break;
    default:
      throw InputError("bench frontend", "--format", "benchmarks run on i420, bgr8 or gray8 (formats OpenCV encodes)");
  }
  f.as_mat = out;
  f.bytes.assign(out.datastart, out.dataend);
  return f;
}

struct CaseResult {
  std::string scene;
  int width = 0, height = 0;
  std::map<std::string, double> cv_ms;   // stage -> median
  std::vector<std::pair<std::string, double>> gpu_pass_ms;  // pass -> median GPU time
  double cv_total = 0, gpu_wall = 0, gpu_sum = 0;
  double frame_ratio = 0;  // median over frames of GPU wall / OpenCV total
  double gpu_wall_profiled = 0;  // wall time of frames with per-pass timestamps
  double edge_f1 = 0;
  std::map<std::string, gpu::MeasuredForm> forms;  // lane layout per pass, as the front end chose it
};

const char* layoutName(int form) { return form == 1 ? "down" : "rows"; }

}  // namespace

int runFrontendBench(const FrontendBenchOptions& o) {
  const image::PixelFormat format = image::parsePixelFormat(o.format, "--format");
  if (o.frames < 1) throw InputError("bench frontend", "--frames", "must be at least 1");
  for (const auto& [w, h] : o.sizes) image::frameBytes(format, w, h);  // refuse bad sizes before any work
  if (o.cv_threads > 0) cv::setNumThreads(o.cv_threads);
  gpu::ContextOptions copt;
  copt.device = o.device;
  gpu::Context ctx(copt);
  std::printf("%s\nOpenCV %s, %d threads; %d timed frames per case; sigma %.2f, thresholds %.0f/%.0f, %s input\n\n",
              machineLine(ctx.deviceInfo().name, ctx.deviceInfo().driver).c_str(), CV_VERSION, cv::getNumThreads(), o.frames,
              o.sigma, o.low, o.high, o.format.c_str());

  std::vector<CaseResult> results;
  for (const auto& [w, h] : o.sizes) {
    for (const std::string scene : {"cube (real, upscaled)", "textured"}) {
      const cv::Mat bgr = scene == "textured" ? texturedScene(w, h) : realScene(o.cube_dir, w, h);
      const Frame frame = encode(bgr, format);
      const geometry::CameraModel cam = benchCamera(w, h);

      // OpenCV pipeline with precomputed fixed-point maps (its fastest remap path).
      const std::vector<float> xy = image::undistortCoordinates(cam);
      cv::Mat map_f(h, w, CV_32FC2, const_cast<float*>(xy.data())), map1, map2;
      cv::convertMaps(map_f, cv::noArray(), map1, map2, CV_16SC2);
      image::FrontendConfig cfg;
      cfg.width = w;
      cfg.height = h;
      cfg.format = format;
      cfg.camera = cam;
      cfg.outputs = image::kOutputEdges;
      cfg.frames_in_flight = 1;
      cfg.hysteresis_rounds = o.hysteresis_rounds;
      image::Frontend fe(ctx, cfg);
      fe.setCanny({o.sigma, o.low, o.high});

      // OpenCV and the GPU alternate frame by frame, so load from other processes on
      // the shared machine falls on both alike; the ratio is also taken per frame.
      // GPU frames alternate too: with per-pass timestamps (the pass table) and
      // without (the wall time a robot sees; timestamps flush on lavapipe).
      std::map<std::string, std::vector<double>> cv_times, pass_times;
      std::vector<double> cv_total, wall, wall_profiled, ratio;
      std::vector<std::string> pass_order;
      cv::Mat gray, und, smooth, cv_edges, gpu_edges;
      auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
      for (int i = 0; i < 2 * o.frames + 4; ++i) {
        const bool profiled = i % 2 == 0;
        fe.setGpuTimestamps(profiled);
        const auto t0 = Clock::now();
        if (frame.cv_to_gray >= 0) cv::cvtColor(frame.as_mat, gray, frame.cv_to_gray);
        else gray = frame.as_mat;
        const auto t1 = Clock::now();
        cv::remap(gray, und, map1, map2, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
        const auto t2 = Clock::now();
        cv::GaussianBlur(und, smooth, cv::Size(0, 0), o.sigma);
        const auto t3 = Clock::now();
        cv::Canny(smooth, cv_edges, o.low, o.high, 3, false);
        const auto t4 = Clock::now();
        const auto out = fe.process(frame.bytes);
        const double gpu_ms = msSince(t4);
        if (i < 4) continue;
        if (profiled) {
          wall_profiled.push_back(gpu_ms);
          if (pass_order.empty())
            for (const auto& p : fe.timings().passes) pass_order.push_back(p.name);
          for (const auto& p : fe.timings().passes) pass_times[p.name].push_back(p.gpu_ms);
          continue;
        }
        cv_times["to_gray"].push_back(ms(t0, t1));
        cv_times["remap"].push_back(ms(t1, t2));
        cv_times["gaussian"].push_back(ms(t2, t3));
        cv_times["canny"].push_back(ms(t3, t4));
        cv_total.push_back(ms(t0, t4));
        wall.push_back(gpu_ms);
        ratio.push_back(gpu_ms / ms(t0, t4));
        if (i == 2 * o.frames + 3)
          gpu_edges = cv::Mat(h, w, CV_8U, const_cast<std::uint8_t*>(out.edges.data), out.edges.stride).clone();
      }

      if (!o.dot_path.empty()) {
        std::ofstream dot(o.dot_path);
        if (!dot) throw InputError(o.dot_path, "--dot", "cannot be written");
        dot << fe.graphDot();
      }

      CaseResult r;
      r.scene = scene;
      r.width = w;
      r.height = h;
      for (auto& [k, v] : cv_times) r.cv_ms[k] = median(v);
      r.cv_total = median(cv_total);
      for (const auto& name : pass_order) {
        r.gpu_pass_ms.emplace_back(name, median(pass_times[name]));
        r.gpu_sum += r.gpu_pass_ms.back().second;
      }
      r.gpu_wall = median(wall);
      r.gpu_wall_profiled = median(wall_profiled);
      r.frame_ratio = median(ratio);
      r.forms = fe.passForms();
      // Agreement of the two edge maps (1-pixel tolerance), as a sanity check.
      cv::Mat gd, cd;
      const cv::Mat k = cv::Mat::ones(3, 3, CV_8U);
      cv::dilate(gpu_edges, gd, k);
      cv::dilate(cv_edges, cd, k);
      const double p = cv::countNonZero(gpu_edges & cd) / std::max(1.0, double(cv::countNonZero(gpu_edges)));
      const double rc = cv::countNonZero(cv_edges & gd) / std::max(1.0, double(cv::countNonZero(cv_edges)));
      r.edge_f1 = p + rc > 0 ? 2 * p * rc / (p + rc) : 0;
      results.push_back(std::move(r));
    }
  }

  nlohmann::json json;
  json["machine"] = machineJson(ctx.deviceInfo().name, ctx.deviceInfo().driver);
  json["opencv_version"] = CV_VERSION;
  json["opencv_threads"] = cv::getNumThreads();
  json["frames"] = o.frames;
  json["format"] = o.format;
  json["params"] = {{"sigma", o.sigma}, {"low", o.low}, {"high", o.high}};
  for (const auto& r : results) {
    std::printf("== %dx%d %s ==\n", r.width, r.height, r.scene.c_str());
    std::printf("  %-22s %12s   (frames with per-pass timestamps)\n", "GPU pass", "median ms");
    for (const auto& [name, ms] : r.gpu_pass_ms) std::printf("  %-22s %12.3f\n", name.c_str(), ms);
    std::printf("  %-22s %12.3f\n", "sum of passes", r.gpu_sum);
    std::printf("  %-22s %12.3f  (with timestamps)\n", "wall per frame", r.gpu_wall_profiled);
    std::printf("  %-22s %12.3f  (no timestamps: upload, submit, run, readback, wait)\n", "wall per frame", r.gpu_wall);
    std::printf("  %-22s %12s\n", "OpenCV stage", "median ms");
    for (const auto& [name, ms] : r.cv_ms) std::printf("  %-22s %12.3f\n", name.c_str(), ms);
    std::printf("  %-22s %12.3f\n", "OpenCV total", r.cv_total);
    std::printf("  ratio GPU wall / OpenCV = %.2f   (per-frame median %.2f; with timestamps %.2f; GPU pass sum / OpenCV = %.2f)\n",
                r.gpu_wall / r.cv_total, r.frame_ratio, r.gpu_wall_profiled / r.cv_total, r.gpu_sum / r.cv_total);
    std::printf("  edge F1 vs OpenCV %.3f\n", r.edge_f1);
    std::printf("  lane layout (measured at start-up: rows / down ms):");
    for (const auto& [name, m] : r.forms) {
      std::printf(" %s %s", name.c_str(), layoutName(m.form));
      if (m.median_ms.size() == 2) std::printf(" (%.2f / %.2f)", m.median_ms[0], m.median_ms[1]);
    }
    std::printf("\n\n");
    nlohmann::json c;
    c["width"] = r.width;
    c["height"] = r.height;
    c["scene"] = r.scene;
    for (const auto& [name, ms] : r.gpu_pass_ms) c["gpu_pass_ms"][name] = ms;
    c["gpu_pass_sum_ms"] = r.gpu_sum;
    c["gpu_wall_ms"] = r.gpu_wall;
    c["gpu_wall_with_timestamps_ms"] = r.gpu_wall_profiled;
    c["opencv_stage_ms"] = r.cv_ms;
    c["opencv_total_ms"] = r.cv_total;
    c["ratio_wall_to_opencv"] = r.gpu_wall / r.cv_total;
    c["ratio_wall_to_opencv_per_frame_median"] = r.frame_ratio;
    c["ratio_pass_sum_to_opencv"] = r.gpu_sum / r.cv_total;
    c["ratio_wall_with_timestamps_to_opencv"] = r.gpu_wall_profiled / r.cv_total;
    c["edge_f1_vs_opencv"] = r.edge_f1;
    for (const auto& [name, m] : r.forms) c["lane_layouts"][name] = {{"layout", layoutName(m.form)}, {"median_ms", m.median_ms}};
    json["cases"].push_back(c);
  }
  // The thesis's GPU front end (Table 6.1, 1024x768 YUV 4:2:2 from a FireWire camera on
  // 2008 hardware), for orientation only: different hardware, and "retrieve" there
  // includes the camera transfer.
  std::printf("thesis Table 6.1 (1024x768, 2008 GPU): retrieve & undistort 5.8 ms, Canny 0.7 ms\n");
  json["thesis_table_6_1_ms"] = {{"retrieve_and_undistort", 5.8}, {"canny", 0.7}};
  // Write to a temporary file and rename: no partial JSON on failure.
  const std::string tmp = o.json_path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw InputError(o.json_path, "--json", "cannot be written");
    out << json.dump(2) << "\n";
  }
  std::filesystem::rename(tmp, o.json_path);
  std::printf("wrote %s\n", o.json_path.c_str());
  return 0;
}

}  // namespace sensable::bench
