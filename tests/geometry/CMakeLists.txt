wayword_add_gtest(geometry_test LABEL portable
  SOURCES surface_priors_test.cpp word_point_test.cpp
  LIBRARIES wayword::geometry)
