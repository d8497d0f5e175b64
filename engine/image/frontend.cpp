#include "engine/image/frontend.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/core/error.h"
#include "engine/gpu/context.h"
#include "engine/gpu/shader_registry.h"
#include "engine/gpu/transfer.h"
#include "engine/image/frontend_impl.h"

namespace sensable::image {
namespace {

constexpr int kMaxRadius = 12;  // MAX_RADIUS of the Gaussian shaders
constexpr std::uint32_t kGaussPush = 32 + 4 * (kMaxRadius + 1);  // rect, sizes, radius, weights

int radiusFor(double sigma) { return static_cast<int>(std::lround(sigma * 6 + 1)) / 2; }

// Binding types: images are read through uniform texel buffers (texel fetches
// vectorise on CPU implementations), written through storage buffers.
constexpr VkDescriptorType kTexel = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
constexpr VkDescriptorType kStorage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
constexpr VkDescriptorType kStorageTexel = VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER;

std::unique_ptr<gpu::ComputePipeline> makePipeline(gpu::Context& ctx, const char* shader, std::vector<VkDescriptorType> bindings,
                                                   std::uint32_t push_bytes,
                                                   std::vector<gpu::SpecializationConstant> constants = {}) {
  gpu::PipelineLayoutDesc layout;
  layout.bindings = std::move(bindings);
  layout.push_constant_bytes = push_bytes;
  return std::make_unique<gpu::ComputePipeline>(ctx, shader, gpu::engineShader(shader), layout, constants);
}

// A block-grid pass in the lane layout `lanes_down`: constant 9 is block_grid.glsl's LANES_DOWN.
BlockPipeline makeBlockPipeline(gpu::Context& ctx, bool lanes_down, const char* shader,
                                std::vector<VkDescriptorType> bindings, std::uint32_t push_bytes,
                                std::vector<gpu::SpecializationConstant> constants = {}) {
  constants.push_back({9, lanes_down ? 1u : 0u});
  return {makePipeline(ctx, shader, std::move(bindings), push_bytes, std::move(constants)), lanes_down};
}

}  // namespace

std::vector<std::uint32_t> gaussianHalfKernel(double sigma) {
  const int radius = radiusFor(sigma);
  std::vector<double> w(static_cast<std::size_t>(radius) + 1);
  double sum = 0;
  for (int i = 0; i <= radius; ++i) {
    w[static_cast<std::size_t>(i)] = std::exp(-(i * i) / (2 * sigma * sigma));
    sum += (i == 0 ? 1 : 2) * w[static_cast<std::size_t>(i)];
  }
  // Quantise from the outermost tap inwards, carrying each rounding error to the next
  // tap (error diffusion, as OpenCV's 8-bit fixed-point kernel does); the centre takes
  // what keeps the total at exactly 256.
  std::vector<std::uint32_t> out(w.size());
  std::uint32_t sides = 0;
  double carried = 0;
  for (std::size_t i = w.size() - 1; i >= 1; --i) {
    const double wanted = 256.0 * w[i] / sum + carried;
    out[i] = static_cast<std::uint32_t>(std::lround(wanted));
    carried = wanted - out[i];
    sides += 2 * out[i];
  }
  out[0] = 256 - sides;
  return out;
}

Frontend::Impl::Impl(gpu::Context& ctx, const FrontendConfig& cfg) : context(ctx), config(cfg) {
  const std::size_t frame_bytes = frameBytes(config.format, config.width, config.height);
  if (config.hysteresis_rounds < 1 || config.hysteresis_rounds > 32)
    throw InputError("front end", "hysteresis_rounds", "must be in [1, 32]");
  if (!(config.max_sigma > 0) || radiusFor(config.max_sigma) > kMaxRadius)
    throw InputError("front end", "max_sigma", "must be in (0, 4]");
  if (config.frames_in_flight < 1 || config.frames_in_flight > 8)
    throw InputError("front end", "frames_in_flight", "must be in [1, 8]");
  if (config.camera) {
    config.camera->validate();
    if (config.camera->width != config.width || config.camera->height != config.height)
      throw InputError("front end", "camera",
                       "calibration is for " + std::to_string(config.camera->width) + "x" +
                           std::to_string(config.camera->height) + " but frames are " + std::to_string(config.width) +
                           "x" + std::to_string(config.height));
    undistort = config.camera->hasDistortion();
  }
  forms = chooseForms();
  stride = Frontend::rowStride(config.width);
  plane_words = Frontend::edgeWordsPerRow(config.width);
  // Inputs are read in words and 16-byte texels, up to 64 bytes past the last pixel.
  for (std::uint32_t s = 0; s < config.frames_in_flight; ++s)
    inputs.emplace_back(context, frame_bytes + 64,
                        VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                            VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                        gpu::MemoryUsage::HostUpload);
  if (undistort) {
    map = buildUndistortMap(*config.camera);
    // Rows padded to the stride so the shader fetches four entries at a time.
    std::vector<std::uint32_t> padded(static_cast<std::size_t>(stride) * config.height, UndistortMap::kOutside);
    for (int y = 0; y < config.height; ++y)
      std::copy_n(map.table.begin() + static_cast<std::ptrdiff_t>(y) * config.width, config.width,
                  padded.begin() + static_cast<std::ptrdiff_t>(y) * stride);
    map.table = {};  // on the device now; frac_bits and max_shift are all the passes need
    map_table = gpu::Buffer(context, padded.size() * 4,
                            VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                            gpu::MemoryUsage::DeviceLocal);
    gpu::uploadBuffer(context, map_table, {reinterpret_cast<const std::uint8_t*>(padded.data()), padded.size() * 4});
  }
  const std::pair<FrontendOutput, int> outputs[] = {{kOutputGray, 1},     {kOutputUndistorted, 1}, {kOutputSmoothed, 1},
                                                     {kOutputGradient, 4}, {kOutputEdges, 1},       {kOutputRgba, 4},
                                                     {kOutputClasses, 1}};
  for (const auto& [output, bpp] : outputs) {
    if (!(config.outputs & output)) continue;
    Readback r{output, {}, bpp};
    const VkDeviceSize bytes = output == kOutputClasses ? VkDeviceSize(plane_words) * config.height * 2 * 4
                                                        : VkDeviceSize(stride) * config.height * bpp;
    for (std::uint32_t s = 0; s < config.frames_in_flight; ++s)
      r.buffers.emplace_back(context, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUsage::HostReadback);
    readbacks.push_back(std::move(r));
  }

  constexpr std::uint32_t kImagePush = 28;            // rect + width, height, stride
  const bool rgba = (config.outputs & kOutputRgba) != 0;
  convert = makeBlockPipeline(context, lanesDown("yuv_convert"), "yuv_convert_comp", {kTexel, kStorage, kStorage, kTexel},
                              kImagePush,
                              {{0, static_cast<std::uint32_t>(config.format)}, {1, rgba ? 1u : 0u},
                               {2, config.width % 16 == 0 ? 1u : 0u}});
  if (undistort)
    remap = makeBlockPipeline(context, lanesDown("undistort"), "undistort_comp", {kTexel, kTexel, kStorage}, kImagePush + 4);
  sobel = makeBlockPipeline(context, lanesDown("sobel"), "sobel_comp", {kTexel, kStorage, kStorage, kTexel}, kImagePush,
                            {{0, (config.outputs & kOutputGradient) ? 1u : 0u}});
  nms = makeBlockPipeline(context, lanesDown("canny_nms"), "canny_nms_comp", {kTexel, kStorage}, kImagePush + 12);
  sweep = makePipeline(context, "canny_hysteresis_comp", {kStorageTexel, kStorage, kStorageTexel}, 36);
  edges = makeBlockPipeline(context, lanesDown("canny_edges"), "canny_edges_comp", {kTexel, kStorage}, kImagePush + 4);
  half_kernel = gaussianHalfKernel(params.sigma);
  buildGraph();
  // A forced choice names every block-grid pass; keep those this graph runs, as a
  // measurement does.
  std::erase_if(forms, [this](const auto& form) {
    for (std::size_t p = 0; p < graph->passCount(); ++p)
      if (graph->passName(static_cast<std::uint32_t>(p)) == form.first) return false;
    return true;
  });
}

const BlockPipeline& Frontend::Impl::gaussianPipeline(bool columns_pass, int radius) {
  auto& cache = columns_pass ? columns : rows;
  auto& pipe = cache[radius];
  if (!pipe.pipeline) {
    const char* pass = columns_pass ? "gaussian_columns" : "gaussian_rows";
    pipe = makeBlockPipeline(context, lanesDown(pass), columns_pass ? "gaussian_columns_comp" : "gaussian_rows_comp",
                             columns_pass ? std::vector{kTexel, kStorage} : std::vector{kTexel, kStorage, kTexel},
                             kGaussPush, {{0, static_cast<std::uint32_t>(radius)}});
  }
  return pipe;
}

bool Frontend::Impl::lanesDown(const char* pass) const {
  const auto it = forms.find(pass);
  return it != forms.end() && it->second.form == 1;
}

std::map<std::string, gpu::MeasuredForm> Frontend::Impl::chooseForms() {
  const gpu::FormPolicy policy = gpu::effectiveFormPolicy(config.pass_forms);
  if (policy == gpu::FormPolicy::First || policy == gpu::FormPolicy::Second) {
    std::map<std::string, gpu::MeasuredForm> forced;
    for (const char* pass : kBlockGridPasses) forced[pass].form = policy == gpu::FormPolicy::Second ? 1 : 0;
    return forced;
  }
  // Everything that decides which passes run and over how many pixels. The Gaussian
  // radius is not in it: the layouts are measured at the default sigma, and the
  // choice then serves every radius that setCanny() picks.
  const std::string group = "frontend " + std::string(formatName(config.format)) + " " + std::to_string(config.width) +
                            "x" + std::to_string(config.height) + (undistort ? " undistorted" : "") +
                            ((config.outputs & kOutputRgba) ? " rgba" : "");
  if (policy == gpu::FormPolicy::Cached)
    if (auto cached = context.passForms().lookup(group); !cached.empty()) return cached;
  auto measured = measureLaneLayouts(context, config);
  context.passForms().store(group, measured);
  return measured;
}

ImageView Frontend::Impl::unpackClasses(const std::uint8_t* planes) {
  // 0 none, 1 weak, 2 strong per pixel, from the strong and weak bit planes.
  classes_host.assign(static_cast<std::size_t>(stride) * config.height, 0);
  const auto* words = reinterpret_cast<const std::uint32_t*>(planes);
  const std::size_t plane = static_cast<std::size_t>(plane_words) * config.height;
  for (int y = 0; y < config.height; ++y)
    for (int x = 0; x < config.width; ++x) {
      const std::size_t w = static_cast<std::size_t>(y) * plane_words + x / 32;
      const std::uint32_t bit = 1u << (x % 32);
      classes_host[static_cast<std::size_t>(y) * stride + x] = (words[w] & bit) ? 2 : (words[plane + w] & bit) ? 1 : 0;
    }
  return {classes_host.data(), config.width, config.height, static_cast<std::size_t>(stride), 1};
}

Frontend::Frontend(gpu::Context& context, const FrontendConfig& config)
    : impl_(std::make_unique<Impl>(context, config)) {}

Frontend::~Frontend() = default;

void Frontend::setCanny(const CannyParams& p) {
  if (!(p.sigma > 0) || p.sigma > impl_->config.max_sigma || !std::isfinite(p.sigma))
    throw InputError("canny", "sigma", "must be in (0, " + std::to_string(impl_->config.max_sigma) + "], got " +
                                           std::to_string(p.sigma));
  if (!std::isfinite(p.low) || !std::isfinite(p.high) || p.low < 0 || p.high < 0)
    throw InputError("canny", "low/high", "thresholds must be finite and non-negative");
  impl_->params = p;
  if (impl_->params.low > impl_->params.high) std::swap(impl_->params.low, impl_->params.high);  // as cv::Canny
  impl_->half_kernel = gaussianHalfKernel(p.sigma);
}

const CannyParams& Frontend::canny() const { return impl_->params; }

void Frontend::setRoi(std::optional<Roi> roi) {
  if (!roi) {
    impl_->roi.reset();
    return;
  }
  if (roi->width < 0 || roi->height < 0) throw InputError("roi", "width/height", "must not be negative");
  Rect r{std::max(roi->x, 0), std::max(roi->y, 0), std::min(roi->x + roi->width, impl_->config.width),
         std::min(roi->y + roi->height, impl_->config.height)};
  if (r.empty()) r = {0, 0, 0, 0};
  impl_->roi = r;
}

void Frontend::submit(std::span<const std::uint8_t> frame) {
  Impl& m = *impl_;
  const std::size_t expected = frameBytes(m.config.format, m.config.width, m.config.height);
  if (frame.size() != expected)
    throw InputError("frame", "size",
                     "expected " + std::to_string(expected) + " bytes for a " + std::to_string(m.config.width) + "x" +
                         std::to_string(m.config.height) + " " + std::string(formatName(m.config.format)) +
                         " frame, got " + std::to_string(frame.size()));
  m.rects = m.planRects();
  const std::uint32_t slot = m.graph->beginFrame();
  std::memcpy(m.inputs[slot].mapped(), frame.data(), m.upload_bytes);
  m.graph->execute();
  m.last_slot = slot;
  m.last_roi = m.rects.classes;
  m.submitted = true;
}

FrontendFrame Frontend::wait() {
  Impl& m = *impl_;
  if (!m.submitted) throw Error("front end: wait() without a submitted frame");
  m.graph->wait();
  FrontendFrame out;
  const Rect& r = m.last_roi;
  out.roi = {r.x0, r.y0, std::min(r.x1, m.config.width) - r.x0, r.y1 - r.y0};
  for (const auto& rb : m.readbacks) {
    ImageView v{rb.buffers[m.last_slot].mapped(), m.config.width, m.config.height,
                static_cast<std::size_t>(m.stride) * rb.bytes_per_pixel, rb.bytes_per_pixel};
    switch (rb.output) {
      case kOutputGray: out.gray = v; break;
      case kOutputUndistorted: out.undistorted = v; break;
      case kOutputSmoothed: out.smoothed = v; break;
      case kOutputGradient: out.gradient = v; break;
      case kOutputEdges: out.edges = v; break;
      case kOutputRgba: out.rgba = v; break;
      case kOutputClasses: out.classes = m.unpackClasses(v.data); break;
    }
  }
  return out;
}

const graph::FrameTimings& Frontend::timings() const { return impl_->graph->timings(); }
void Frontend::setGpuTimestamps(bool enabled) { impl_->graph->setGpuTimestamps(enabled); }
std::string Frontend::graphDot() const { return impl_->graph->dot(); }
const FrontendConfig& Frontend::config() const { return impl_->config; }
const std::map<std::string, gpu::MeasuredForm>& Frontend::passForms() const { return impl_->forms; }

}  // namespace sensable::image
