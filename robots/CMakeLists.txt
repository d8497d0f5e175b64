# Robot descriptions (YAML data) and their reader; free of Vulkan.
add_library(sensable_robots STATIC foot_localiser.cpp head_servo.cpp robot_model.cpp)
target_include_directories(sensable_robots PUBLIC "${PROJECT_SOURCE_DIR}")
target_compile_definitions(sensable_robots PRIVATE SENSABLE_ROBOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sensable_robots PUBLIC sensable_maps sensable_view_measures PRIVATE sensable_warnings yaml-cpp)
