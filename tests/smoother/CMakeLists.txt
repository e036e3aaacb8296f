wayword_add_gtest(smoother_test LABEL portable
  SOURCES dataset_test.cpp factors_test.cpp incremental_smoother_test.cpp odometry_composer_test.cpp
    pose_graph_2d_test.cpp
  LIBRARIES wayword::smoother)
