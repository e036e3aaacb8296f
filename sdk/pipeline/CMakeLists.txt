# wayword::pipeline: a HAL source -> spotter thread -> mapper thread -> publisher
# thread, joined by fixed-capacity SPSC queues; the configuration file reader.
add_library(wayword_pipeline
  src/pipeline.cpp
  src/pipeline_config.cpp
  src/replay_rectifier.cpp)
add_library(wayword::pipeline ALIAS wayword_pipeline)
target_include_directories(wayword_pipeline PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wayword_pipeline
  PUBLIC wayword::core wayword::hal wayword::textspot wayword::geometry wayword::mapping
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
wayword_set_warnings(wayword_pipeline)
