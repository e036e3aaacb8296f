# wayword::textspot: the first paper's text spotter: junction binary patterns on a
# Gaussian pyramid, word proposals, decoders. Detection and proposals take plain
# image views; the decoder warps crops with OpenCV (core, imgproc).
add_library(wayword_textspot
  src/extremal_regions.cpp
  src/image_pyramid.cpp
  src/junction.cpp
  src/junction_decoder.cpp
  src/junction_detector.cpp
  src/letter_count.cpp
  src/letter_metrics.cpp
  src/model_bank.cpp
  src/motion_deblur.cpp
  src/placement_verifier.cpp
  src/placement_check.cpp
  src/resample_taps.cpp
  src/sign_reader.cpp
  src/solid_columns.cpp
  src/text_line.cpp
  src/text_vanishing.cpp
  src/text_spotter.cpp
  src/verifier_training.cpp
  src/word_proposals.cpp
)
add_library(wayword::textspot ALIAS wayword_textspot)
target_include_directories(wayword_textspot PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wayword_textspot PUBLIC wayword::core opencv_core PRIVATE opencv_imgproc)
wayword_set_warnings(wayword_textspot)
if(TARGET opencv_freetype)
  target_link_libraries(wayword_textspot PRIVATE opencv_freetype)
  target_compile_definitions(wayword_textspot PRIVATE WAYWORD_HAVE_FREETYPE)
endif()

# Word windows rectified onto their wall from the depth frame, where wayword::geometry
# (Eigen) is: the pipeline and `wayword train` pass one to TextSpotter::spot().
if(TARGET wayword::geometry)
  target_sources(wayword_textspot PRIVATE src/occlusion.cpp src/region_proposals.cpp src/wall_rectifier.cpp)
  target_link_libraries(wayword_textspot PUBLIC wayword::geometry)
  target_compile_definitions(wayword_textspot PUBLIC WAYWORD_HAVE_RECTIFIER)
endif()

# The Tesseract decoder (the paper's comparison), where Debian's libtesseract-dev is.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(WAYWORD_TESSERACT QUIET IMPORTED_TARGET tesseract)
endif()
if(WAYWORD_TESSERACT_FOUND)
  target_sources(wayword_textspot PRIVATE src/tesseract_decoder.cpp)
  target_link_libraries(wayword_textspot PRIVATE PkgConfig::WAYWORD_TESSERACT)
  target_compile_definitions(wayword_textspot PUBLIC WAYWORD_HAVE_TESSERACT)
endif()
