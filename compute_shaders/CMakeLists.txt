# Every GLSL source here is compiled to SPIR-V, validated and embedded.
file(GLOB SENSABLE_SHADER_SOURCES CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/*.comp" "${CMAKE_CURRENT_SOURCE_DIR}/*.vert" "${CMAKE_CURRENT_SOURCE_DIR}/*.frag")
sensable_embed_shaders(sensable_engine_shaders
  TABLE_FUNCTION engineShaders
  INCLUDE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/include"
  SOURCES ${SENSABLE_SHADER_SOURCES})
