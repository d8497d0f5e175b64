find_package(Catch2 2 REQUIRED)
include(Catch)

file(GLOB SENSABLE_TEST_SHADERS CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.comp" "${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.vert"
  "${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.frag")
sensable_embed_shaders(sensable_test_shaders
  TABLE_FUNCTION testShaders
  INCLUDE_DIR "${PROJECT_SOURCE_DIR}/compute_shaders/include"
  SOURCES ${SENSABLE_TEST_SHADERS})

add_executable(sensable_tests
  support/gpu_test.cpp
  support/images.cpp
  test_frame_graph.cpp
  test_frontend_canny.cpp
  test_frontend_convert.cpp
  test_gpu.cpp
  test_inputs.cpp
)
target_link_libraries(sensable_tests PRIVATE sensable_engine sensable_test_shaders sensable_warnings Catch2::Catch2
                      ${OpenCV_LIBS})
target_include_directories(sensable_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# Validation on for every test; results of one test never depend on another's cache.
set(SENSABLE_TEST_ENV "SENSABLE_VALIDATION=1;XDG_RUNTIME_DIR=/tmp")
catch_discover_tests(sensable_tests PROPERTIES ENVIRONMENT "${SENSABLE_TEST_ENV}")
