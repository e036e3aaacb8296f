# wayword::mapping: text landmarks on top of the VIO: keyframes, data association
# verified against the smoother's covariance, loop closures, OCR string matching.
add_library(wayword_mapping
  src/text_match.cpp
  src/text_mapper.cpp
  src/vio_noise.cpp)
add_library(wayword::mapping ALIAS wayword_mapping)
target_include_directories(wayword_mapping PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wayword_mapping PUBLIC wayword::core wayword::smoother Eigen3::Eigen)
wayword_set_warnings(wayword_mapping)
