# Planners see maps, robots and cost terms through plain C++ types; no Vulkan here.
add_library(sensable_planners STATIC
  footstep/footstep_planner.cpp
  footstep/heuristic.cpp
  footstep/step_checker.cpp
  footstep/swing.cpp
  footstep/termination.cpp
  footstep/torso_guide.cpp
  footstep/visibility_cost.cpp
  perception/view_terms.cpp
)
target_include_directories(sensable_planners PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(sensable_planners PUBLIC sensable_maps sensable_robots sensable_view_measures PRIVATE sensable_warnings)

# Perception-aware cost terms: they ask the GPU visibility engine, so they live in a
# library of their own and planners that do not need them stay free of Vulkan.
add_library(sensable_perception_planning STATIC
  perception/torso_view_cost.cpp
  perception/view_task.cpp
)
target_link_libraries(sensable_perception_planning PUBLIC sensable_planners sensable_engine PRIVATE sensable_warnings)
