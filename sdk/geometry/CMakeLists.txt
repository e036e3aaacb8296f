# wayword::geometry: camera models, back-projection of word quads through the
# registered depth frame (the first paper's range and bearing of a text landmark).
# Eigen only; no OpenCV, no HAL.
add_library(wayword_geometry
  src/pinhole_camera.cpp
  src/surface_priors.cpp
  src/word_point.cpp)
add_library(wayword::geometry ALIAS wayword_geometry)
target_include_directories(wayword_geometry PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wayword_geometry PUBLIC wayword::core Eigen3::Eigen)
wayword_set_warnings(wayword_geometry)
