#define CATCH_CONFIG_RUNNER
#include "tests/support/gpu_test.h"

#include <spdlog/spdlog.h>

#include <memory>

namespace sensable::test {
std::unique_ptr<gpu::Context> g_context;

gpu::Context& context() {
  if (!g_context) {
    gpu::ContextOptions options;
    options.validation = true;
    g_context = std::make_unique<gpu::Context>(options);
  }
  return *g_context;
}

std::span<const std::uint32_t> testShader(std::string_view name) { return gpu::findShader(gpu::generated::testShaders(), name); }

}  // namespace sensable::test

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::warn);
  const int result = Catch::Session().run(argc, argv);
  // Belt and braces: a validation error anywhere fails the process.
  const std::uint64_t errors = sensable::test::g_context ? sensable::test::g_context->validationErrors() : 0;
  sensable::test::g_context.reset();
  if (errors) {
    spdlog::error("{} Vulkan validation error(s) during the tests", errors);
    return result ? result : 1;
  }
  return result;
}
