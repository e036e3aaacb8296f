# wayword::pubsub: the map, poses and detections over DDS (Cyclone DDS 0.10, C API)
# in ROS 2's topic and type conventions, behind a small RAII C++ API. Built where
# Debian's cyclonedds-dev is; everything else builds and tests without it.
find_package(CycloneDDS QUIET CONFIG)
if(NOT CycloneDDS_FOUND)
  message(STATUS "wayword::pubsub skipped (Cyclone DDS, cyclonedds-dev, not found)")
  return()
endif()
# idlc generates C: its sources join wayword_pubsub.
enable_language(C)
idlc_generate(TARGET wayword_ros_messages FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/ros_messages.idl)
# The generated C in a library of its own, built without the C++ warning set.
add_library(wayword_ros_types STATIC)
target_link_libraries(wayword_ros_types PRIVATE wayword_ros_messages PUBLIC CycloneDDS::ddsc)
target_include_directories(wayword_ros_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
add_library(wayword_pubsub
  src/dds_entities.cpp
  src/map_publisher.cpp
  src/map_subscriber.cpp)
add_library(wayword::pubsub ALIAS wayword_pubsub)
target_include_directories(wayword_pubsub PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wayword_pubsub PUBLIC wayword::core PRIVATE wayword_ros_types CycloneDDS::ddsc)
wayword_set_warnings(wayword_pubsub)
set(WAYWORD_HAVE_PUBSUB ON PARENT_SCOPE)
