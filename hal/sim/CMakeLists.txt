# wayword::hal_sim: the simulated Tango-like device (scene, renderer, motion, sensors).
add_library(wayword_hal_sim
  src/camera_model.cpp
  src/renderer.cpp
  src/trajectory.cpp
  src/scene.cpp
  src/sensors.cpp
  src/sim_source.cpp
  src/world.cpp
)
add_library(wayword::hal_sim ALIAS wayword_hal_sim)
target_include_directories(wayword_hal_sim
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wayword_hal_sim
  PUBLIC wayword::hal wayword::core Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_freetype opencv_calib3d)
wayword_set_warnings(wayword_hal_sim)
