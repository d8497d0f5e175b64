cmake_minimum_required(VERSION 3.25)
project(sensable VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SENSABLE_WERROR "Treat compiler warnings as errors" OFF)
option(SENSABLE_BUILD_TESTS "Build the Catch2 test suite" ON)
# The device-fault hook (engine/gpu/fault_injection.h) is built where the tests are,
# and left out of a build without them, such as an installed package.
option(SENSABLE_FAULT_INJECTION "Build the Vulkan fault-injection hook the tests use" ${SENSABLE_BUILD_TESTS})
option(SENSABLE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; see the fuzz preset)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_library(sensable_warnings INTERFACE)
target_compile_options(sensable_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion-null)
if(SENSABLE_WERROR)
  target_compile_options(sensable_warnings INTERFACE -Werror)
endif()

find_package(Vulkan REQUIRED)
find_package(spdlog REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio features2d)  # features2d: cv::SIFT, the reference
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TinyGLTF REQUIRED)  # Debian ships it as a shared library
find_package(yaml-cpp REQUIRED)  # tracker configuration files
# FLANN (the design card's matcher) is used header-only; its serialisation needs LZ4.
find_path(FLANN_INCLUDE_DIR flann/flann.hpp REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_VAL spirv-val REQUIRED)

include(cmake/EmbedShaders.cmake)

add_subdirectory(compute_shaders)
add_subdirectory(engine)
add_subdirectory(planners)
add_subdirectory(robots)
add_subdirectory(scenes)
add_subdirectory(bench)  # the sensable CLI runs the benchmarks too
add_subdirectory(tools)
if(SENSABLE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SENSABLE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
