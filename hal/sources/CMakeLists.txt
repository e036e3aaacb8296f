# wayword::hal_sources: opens any backend by URI (replay:DIR, sim:...). Kept apart
# from wayword::hal so that the HAL's core knows no backend beyond the replay.
add_library(wayword_hal_sources src/open_source.cpp)
add_library(wayword::hal_sources ALIAS wayword_hal_sources)
target_include_directories(wayword_hal_sources PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wayword_hal_sources PUBLIC wayword::hal wayword::core)
if(WAYWORD_HAVE_SIM)
  target_link_libraries(wayword_hal_sources PRIVATE wayword::hal_sim)
  target_compile_definitions(wayword_hal_sources PRIVATE WAYWORD_HAVE_SIM)
endif()
wayword_set_warnings(wayword_hal_sources)
