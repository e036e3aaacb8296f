wayword_add_gtest(mapping_test LABEL portable
  SOURCES text_match_test.cpp text_mapper_test.cpp
  LIBRARIES wayword::mapping)
