# libFuzzer targets, one per parser (tools/fuzz.sh builds and runs them). Configured
# with SENSABLE_FUZZ=ON and clang (the `fuzz` preset): every library is compiled with
# ASan, UBSan and libFuzzer's coverage. Only the parsers' sources are built here, not
# the whole engine, so that CI's short runs cost a few minutes of build.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SENSABLE_FUZZ needs clang (libFuzzer): configure with the fuzz preset")
endif()

add_library(sensable_fuzz_parsers STATIC
  ${PROJECT_SOURCE_DIR}/bench/suite.cpp
  ${PROJECT_SOURCE_DIR}/bench/walk_scenario.cpp
  ${PROJECT_SOURCE_DIR}/engine/eval/reference_poses.cpp
  ${PROJECT_SOURCE_DIR}/engine/geometry/camera.cpp
  ${PROJECT_SOURCE_DIR}/engine/geometry/pose_io.cpp
  ${PROJECT_SOURCE_DIR}/engine/geometry/se3.cpp
  ${PROJECT_SOURCE_DIR}/engine/image/pixel_format.cpp
  ${PROJECT_SOURCE_DIR}/engine/perception/colour_classes.cpp
  ${PROJECT_SOURCE_DIR}/engine/render/load_cao.cpp
  ${PROJECT_SOURCE_DIR}/engine/render/load_gltf.cpp
  ${PROJECT_SOURCE_DIR}/engine/render/load_model.cpp
  ${PROJECT_SOURCE_DIR}/engine/render/load_wrl.cpp
  ${PROJECT_SOURCE_DIR}/engine/render/model.cpp
  ${PROJECT_SOURCE_DIR}/engine/render/procedural.cpp
  ${PROJECT_SOURCE_DIR}/engine/render/scene.cpp
  ${PROJECT_SOURCE_DIR}/engine/render/shapes.cpp
  ${PROJECT_SOURCE_DIR}/engine/render/token_cursor.cpp
  ${PROJECT_SOURCE_DIR}/engine/track/tracker_config.cpp
  fuzz_parsers.cpp
)
target_include_directories(sensable_fuzz_parsers PUBLIC "${PROJECT_SOURCE_DIR}")
target_include_directories(sensable_fuzz_parsers SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(sensable_fuzz_parsers PUBLIC SENSABLE_SCENES_DIR="${SENSABLE_SCENES_DIR}")
target_link_libraries(sensable_fuzz_parsers
  PUBLIC sensable_core sensable_maps sensable_planners sensable_robots Eigen3::Eigen spdlog::spdlog Vulkan::Headers
  PRIVATE sensable_warnings ${OpenCV_LIBS} TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json yaml-cpp)

set(SENSABLE_FUZZ_TARGETS cao wrl gltf camera pose suite walk_scenario robot colour_classes scene tracker_config)
add_custom_target(fuzz_targets)
foreach(name IN LISTS SENSABLE_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_main.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE SENSABLE_FUZZ_TARGET="${name}")
  target_link_libraries(fuzz_${name} PRIVATE sensable_fuzz_parsers sensable_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_targets fuzz_${name})
endforeach()
