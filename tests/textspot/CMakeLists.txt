wayword_add_gtest(textspot_test LABEL portable
  SOURCES extremal_regions_test.cpp junction_decoder_test.cpp junction_test.cpp letter_count_test.cpp lexicon_test.cpp model_bank_test.cpp placement_check_test.cpp tesseract_decoder_test.cpp text_line_test.cpp text_spotter_test.cpp
    motion_deblur_test.cpp placement_verifier_test.cpp resample_taps_test.cpp sign_reader_test.cpp rounding_test.cpp solid_columns_test.cpp text_vanishing_test.cpp word_proposals_test.cpp
  LIBRARIES wayword::textspot opencv_core opencv_imgproc opencv_imgcodecs)
# The detector's FAST against OpenCV's (features2d, which the arm64 sysroot does not carry).
if(TARGET opencv_features2d)
  target_sources(textspot_test PRIVATE fast_corners_test.cpp)
  target_link_libraries(textspot_test PRIVATE opencv_features2d)
endif()
if(TARGET wayword::geometry)
  target_sources(textspot_test PRIVATE occlusion_test.cpp region_proposals_test.cpp wall_rectifier_test.cpp)
endif()
