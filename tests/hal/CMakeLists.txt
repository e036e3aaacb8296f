wayword_add_gtest(hal_test LABEL portable
  SOURCES bad_replay_test.cpp calibration_test.cpp frame_pool_test.cpp pacing_test.cpp
          recorder_test.cpp replay_source_test.cpp replay_text_test.cpp
  LIBRARIES wayword::hal opencv_core opencv_imgcodecs)
