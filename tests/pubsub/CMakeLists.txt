wayword_add_gtest(pubsub_test LABEL pubsub
  SOURCES map_pubsub_test.cpp
  LIBRARIES wayword::pubsub)
target_compile_definitions(pubsub_test PRIVATE
  WAYWORD_DDS_LOOPBACK_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/../data/cyclonedds_loopback.xml")
