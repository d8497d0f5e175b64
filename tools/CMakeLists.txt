add_library(sensable_cli_options STATIC bench_run.cpp cli_errors.cpp cli_options.cpp frame_source.cpp init_command.cpp perception_plots.cpp plots.cpp render_sequence.cpp sim_command.cpp soak_command.cpp calibrate_colours.cpp track_command.cpp
            run_tracker.cpp tracking_inputs.cpp grid_export.cpp visibility_map_command.cpp)
target_link_libraries(sensable_cli_options PUBLIC sensable_engine sensable_bench CLI11::CLI11 PRIVATE sensable_warnings
                      nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_include_directories(sensable_cli_options SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

add_executable(sensable sensable.cpp)
target_link_libraries(sensable PRIVATE sensable_engine sensable_bench sensable_cli_options sensable_warnings)
