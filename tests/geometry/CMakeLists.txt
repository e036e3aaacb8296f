wayword_add_gtest(geometry_test LABEL portable
  SOURCES word_point_test.cpp
  LIBRARIES wayword::geometry)
