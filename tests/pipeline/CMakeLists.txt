wayword_add_gtest(pipeline_test LABEL pipeline
  SOURCES pipeline_config_test.cpp pipeline_test.cpp sign_tracker_test.cpp
  LIBRARIES wayword::pipeline wayword::hal_sources)
if(WAYWORD_HAVE_SIM)
  target_compile_definitions(pipeline_test PRIVATE WAYWORD_HAVE_SIM)
endif()
