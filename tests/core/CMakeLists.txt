wayword_add_gtest(core_test LABEL portable
  SOURCES arena_test.cpp fixed_vector_test.cpp spsc_queue_test.cpp stage_timer_test.cpp
          status_test.cpp thread_test.cpp
  LIBRARIES wayword::core)
