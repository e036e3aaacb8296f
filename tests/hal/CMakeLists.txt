wayword_add_gtest(hal_test LABEL portable
  SOURCES bad_replay_test.cpp calibration_test.cpp frame_pool_test.cpp pacing_test.cpp
          recorder_test.cpp replay_source_test.cpp replay_text_test.cpp
  LIBRARIES wayword::hal opencv_core opencv_imgcodecs)
# replay_text.h is private to the HAL; its unit test reaches it on purpose.
target_include_directories(hal_test PRIVATE ${PROJECT_SOURCE_DIR}/hal/src)
