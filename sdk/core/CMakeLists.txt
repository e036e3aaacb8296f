# wayword::core: errors, fixed-capacity containers, arena, SPSC queue, pinned
# threads, clocks, stage timing. Depends on the C++ standard library only.
add_library(wayword_core
  src/arena.cpp
  src/clock.cpp
  src/stage_timer.cpp
  src/status.cpp
  src/thread.cpp
)
add_library(wayword::core ALIAS wayword_core)
target_include_directories(wayword_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wayword_core PUBLIC Threads::Threads)
target_compile_features(wayword_core PUBLIC cxx_std_20)
wayword_set_warnings(wayword_core)
