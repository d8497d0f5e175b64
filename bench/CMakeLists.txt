# Benchmark programs: each prints a table and writes JSON. Never run as timed tests.
add_library(sensable_bench STATIC access_bench.cpp head_camera_walk.cpp perception_footsteps_bench.cpp bench_util.cpp footstep_bench.cpp frontend_bench.cpp overhead_bench.cpp overhead_scene.cpp init_bench.cpp init_trials.cpp overhead_camera_sim.cpp head_sensor_sim.cpp sim_world.cpp sift_quality.cpp render_bench.cpp soak_bench.cpp step_judge.cpp
            stairs_cao.cpp suite.cpp track_bench.cpp visibility_bench.cpp visibility_cases.cpp walk_perception.cpp walk_picture.cpp walk_scenario.cpp walk_sim.cpp)
target_link_libraries(sensable_bench PUBLIC sensable_engine sensable_planners sensable_perception_planning PRIVATE sensable_warnings nlohmann_json::nlohmann_json yaml-cpp
                      ${OpenCV_LIBS})
target_include_directories(sensable_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(sensable_bench PUBLIC SENSABLE_SCENES_DIR="${SENSABLE_SCENES_DIR}")

# ViSP's vpMbGenericTracker is the tracking bench's baseline: optional and bench-only.
# Debian splits ViSP into per-module packages, and only the libvisp-dev metapackage
# (150 packages with GTK and ImageMagick) ships the CMake config, so the mbt module's
# header and libraries are found directly.
find_path(VISP_MBT_INCLUDE_DIR visp3/mbt/vpMbGenericTracker.h PATH_SUFFIXES ${CMAKE_LIBRARY_ARCHITECTURE})
find_library(VISP_MBT_LIBRARY visp_mbt)
find_library(VISP_CORE_LIBRARY visp_core)
find_library(VISP_ME_LIBRARY visp_me)
find_library(VISP_KLT_LIBRARY visp_klt)  # the edge+KLT baseline
if(VISP_MBT_INCLUDE_DIR AND VISP_MBT_LIBRARY AND VISP_CORE_LIBRARY AND VISP_ME_LIBRARY AND VISP_KLT_LIBRARY)
  message(STATUS "ViSP mbt found: bench track compares with vpMbGenericTracker")
  # ViSP 3.5's headers declare constructors as template-ids, which C++20 forbids.
  add_library(sensable_visp_baseline STATIC visp_baseline.cpp)
  set_target_properties(sensable_visp_baseline PROPERTIES CXX_STANDARD 17)
  target_include_directories(sensable_visp_baseline PRIVATE ${PROJECT_SOURCE_DIR})
  target_include_directories(sensable_visp_baseline SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})  # ViSP's headers include OpenCV's
  target_link_libraries(sensable_visp_baseline PRIVATE sensable_warnings Eigen3::Eigen ${VISP_MBT_LIBRARY} ${VISP_ME_LIBRARY}
                        ${VISP_KLT_LIBRARY} ${VISP_CORE_LIBRARY})
  target_link_libraries(sensable_bench PRIVATE sensable_visp_baseline)
else()
  message(STATUS "ViSP mbt not found: bench track runs without its baseline (apt install libvisp-mbt-dev)")
  target_sources(sensable_bench PRIVATE visp_baseline_absent.cpp)
endif()

add_executable(bench_frontend bench_frontend_main.cpp)
target_link_libraries(bench_frontend PRIVATE sensable_bench sensable_cli_options sensable_warnings)
