# core: errors and files, shared by every library. maps: grid and time-parameterised
# maps, free of Vulkan so that the planners can use them alone.
add_library(sensable_core STATIC
  core/atomic_file.cpp
  core/base64.cpp
  core/cache_dir.cpp
  core/error.cpp
  core/file_pattern.cpp
  core/host_info.cpp
)
target_include_directories(sensable_core PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(sensable_core PRIVATE sensable_warnings)

add_library(sensable_maps STATIC
  maps/cell_runs.cpp
  maps/grid_map.cpp
  maps/obstacle.cpp
  maps/obstacle_tracker.cpp
  maps/planar.cpp
  maps/timed_map.cpp
)
target_link_libraries(sensable_maps PUBLIC sensable_core Eigen3::Eigen PRIVATE sensable_warnings)

# The thesis's view measures (head angles, visibility cost, perceptive capability):
# plain functions the planners use without a GPU.
add_library(sensable_view_measures STATIC
  visibility/view_measures.cpp
)
target_link_libraries(sensable_view_measures PUBLIC sensable_core Eigen3::Eigen PRIVATE sensable_warnings)

# The engine library: gpu (device layer), graph (frame graph), geometry (cameras),
# image (front end), render (models, edge models, raster passes).
add_library(sensable_engine STATIC
  gpu/context.cpp
  gpu/descriptors.cpp
  gpu/gpu_error.cpp
  gpu/device_selection.cpp
  gpu/memory.cpp
  gpu/pipeline.cpp
  gpu/pass_forms.cpp
  gpu/pipeline_cache.cpp
  gpu/resources.cpp
  gpu/shader_registry.cpp
  gpu/timestamps.cpp
  gpu/transfer.cpp
  gpu/vk_check.cpp
  graph/frame_graph.cpp
  graph/frame_graph_compile.cpp
  graph/frame_graph_dot.cpp
  graph/frame_graph_execute.cpp
  graph/resource.cpp
  graph/storage_binding.cpp
  eval/feature_metrics.cpp
  eval/pose_metrics.cpp
  eval/reference_poses.cpp
  geometry/camera.cpp
  geometry/ground_plane.cpp
  geometry/pose_io.cpp
  geometry/projection.cpp
  geometry/se3.cpp
  image/frontend.cpp
  image/frontend_forms.cpp
  image/frontend_passes.cpp
  image/pixel_format.cpp
  image/undistort_map.cpp
  init/acquisition.cpp
  init/initializer.cpp
  init/model_views.cpp
  init/photo_texture.cpp
  init/posit.cpp
  init/sift.cpp
  init/view_cache.cpp
  init/view_matching.cpp
  maps/range_height_gpu.cpp
  perception/blobs.cpp
  perception/colour_classes.cpp
  perception/floor_mosaic.cpp
  perception/morphology_pipeline.cpp
  perception/overhead_localiser.cpp
  perception/overhead_perception.cpp
  perception/overhead_segmenter.cpp
  maps/range_height_map.cpp
  maps/scene_height_map.cpp
  render/edge_model.cpp
  render/load_cao.cpp
  render/load_gltf.cpp
  render/load_model.cpp
  render/load_wrl.cpp
  render/model.cpp
  render/procedural.cpp
  render/save_gltf.cpp
  render/renderer.cpp
  render/scene.cpp
  render/camera_image.cpp
  render/sequence.cpp
  render/shapes.cpp
  render/token_cursor.cpp
  render/trajectory.cpp
  track/control_nodes.cpp
  track/occluder_outline.cpp
  track/edge_search.cpp
  track/irls.cpp
  track/jacobian.cpp
  track/pose_filter.cpp
  track/tracker.cpp
  track/tracker_config.cpp
  visibility/predicted_covariance.cpp
  visibility/reference.cpp
  visibility/screen_triangles.cpp
  visibility/tile_binning.cpp
  visibility/triangle_bvh.cpp
  visibility/view_geometry.cpp
  visibility/visibility.cpp
  visibility/visibility_engine.cpp
  visibility/visibility_map.cpp
)
target_include_directories(sensable_engine PUBLIC "${PROJECT_SOURCE_DIR}")
if(SENSABLE_FAULT_INJECTION)  # test builds: tests can make chosen Vulkan calls fail
  target_sources(sensable_engine PRIVATE gpu/fault_injection.cpp)
  target_compile_definitions(sensable_engine PUBLIC SENSABLE_FAULT_INJECTION)
endif()
target_link_libraries(sensable_engine
  PUBLIC sensable_core sensable_maps sensable_view_measures Vulkan::Vulkan spdlog::spdlog Eigen3::Eigen
  PRIVATE sensable_engine_shaders sensable_warnings ${OpenCV_LIBS} TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json yaml-cpp
          ${LZ4_LIBRARY})
target_include_directories(sensable_engine SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
