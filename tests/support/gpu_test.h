#pragma once
// Shared GPU fixture for the tests: one validated Context per test process, and
// GPU_TEST_CASE, which fails a test case that provoked any validation error.
#include <catch2/catch.hpp>

#include <cstdint>

#include "engine/gpu/context.h"
#include "engine/gpu/shader_registry.h"

namespace sensable::test {

// Lavapipe (or SENSABLE_DEVICE) with VK_LAYER_KHRONOS_validation and sync validation.
gpu::Context& context();

// Shaders compiled from tests/shaders.
std::span<const std::uint32_t> testShader(std::string_view name);

}  // namespace sensable::test

namespace sensable::gpu::generated {
const ShaderTable& testShaders();
}

#define SENSABLE_CONCAT_(a, b) a##b
#define SENSABLE_CONCAT(a, b) SENSABLE_CONCAT_(a, b)
#define SENSABLE_GPU_TEST_(body, name, tags)                                                     \
  static void body();                                                                            \
  TEST_CASE(name, tags) {                                                                        \
    const std::uint64_t errors_before = ::sensable::test::context().validationErrors();          \
    body();                                                                                      \
    INFO("Vulkan validation errors are logged above");                                           \
    CHECK(::sensable::test::context().validationErrors() == errors_before);                      \
  }                                                                                              \
  static void body()
#define GPU_TEST_CASE(name, tags) SENSABLE_GPU_TEST_(SENSABLE_CONCAT(gpu_test_body_, __LINE__), name, tags)
