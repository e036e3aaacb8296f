wayword_add_gtest(pipeline_test LABEL pipeline
  SOURCES pipeline_config_test.cpp pipeline_test.cpp
  LIBRARIES wayword::pipeline wayword::hal_sources)
