# Benchmark programs: each prints a table and writes JSON. Never run as timed tests.
add_library(sensable_bench STATIC bench_util.cpp frontend_bench.cpp render_bench.cpp track_bench.cpp)
target_link_libraries(sensable_bench PUBLIC sensable_engine PRIVATE sensable_warnings nlohmann_json::nlohmann_json
                      ${OpenCV_LIBS})
target_include_directories(sensable_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(sensable_bench PUBLIC SENSABLE_SCENES_DIR="${SENSABLE_SCENES_DIR}")

add_executable(bench_frontend bench_frontend_main.cpp)
target_link_libraries(bench_frontend PRIVATE sensable_bench sensable_cli_options sensable_warnings)
