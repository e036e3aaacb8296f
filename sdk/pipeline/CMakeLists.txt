# wayword::pipeline: a HAL source -> spotter thread -> mapper thread -> publisher
# thread, joined by fixed-capacity SPSC queues; the configuration file reader.
add_library(wayword_pipeline
  src/pipeline.cpp
  src/pipeline_config.cpp
  src/replay_rectifier.cpp
  src/sign_tracker.cpp)
add_library(wayword::pipeline ALIAS wayword_pipeline)
target_include_directories(wayword_pipeline PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wayword_pipeline
  PUBLIC wayword::core wayword::hal wayword::textspot wayword::geometry wayword::mapping
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
wayword_set_warnings(wayword_pipeline)
# Pipeline::Impl holds queues of this file's internal types; included into a unity batch
# the file is no longer the main file and GCC refuses that (-Wsubobject-linkage).
set_source_files_properties(src/pipeline.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
