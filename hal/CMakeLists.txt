# wayword::hal: sample types, frame pools, the Source interface and its backends.
# Depends on wayword::core and OpenCV (image codecs, FileStorage) only; it knows
# nothing of the SDK components above it.
add_library(wayword_hal
  src/calibration.cpp
  src/frame_pool.cpp
  src/image_file.cpp
  src/recorder.cpp
  src/replay_dataset.cpp
  src/replay_source.cpp
  src/replay_text.cpp
  src/samples.cpp
)
add_library(wayword::hal ALIAS wayword_hal)
target_include_directories(wayword_hal
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wayword_hal
  PUBLIC wayword::core
  PRIVATE opencv_core opencv_imgcodecs)
wayword_set_warnings(wayword_hal)

# The simulated device: a backend of its own, built where Eigen and OpenCV's
# freetype module (libopencv-contrib-dev) exist. The arm64 sysroot has neither: a
# phone has no use for a simulator.
if(TARGET Eigen3::Eigen AND TARGET opencv_freetype)
  add_subdirectory(sim)
  set(WAYWORD_HAVE_SIM ON)
else()
  message(STATUS "wayword::hal_sim skipped (needs Eigen3 and OpenCV freetype)")
  set(WAYWORD_HAVE_SIM OFF)
endif()
set(WAYWORD_HAVE_SIM ${WAYWORD_HAVE_SIM} PARENT_SCOPE)
add_subdirectory(sources)
