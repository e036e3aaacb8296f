# wayword::textspot: the first paper's text spotter: junction binary patterns on a
# Gaussian pyramid, word proposals, decoders. Depends on core only (images come in
# as plain views), so it builds for every target.
add_library(wayword_textspot
  src/image_pyramid.cpp
  src/junction.cpp
  src/junction_detector.cpp
  src/word_proposals.cpp
)
add_library(wayword::textspot ALIAS wayword_textspot)
target_include_directories(wayword_textspot PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wayword_textspot PUBLIC wayword::core)
wayword_set_warnings(wayword_textspot)
