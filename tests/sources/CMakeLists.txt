wayword_add_gtest(sources_test LABEL portable SOURCES open_source_test.cpp LIBRARIES wayword::hal_sources)
if(WAYWORD_HAVE_SIM)
  target_compile_definitions(sources_test PRIVATE WAYWORD_HAVE_SIM)
endif()
