# Scene files are data; tests load every one of them from this directory.
set(SENSABLE_SCENES_DIR "${CMAKE_CURRENT_SOURCE_DIR}" CACHE INTERNAL "scene files")
