wayword_add_gtest(sim_test LABEL sim
  SOURCES depth_geometry_test.cpp imu_vio_test.cpp scene_test.cpp sim_source_test.cpp word_quad_test.cpp
  LIBRARIES wayword::hal_sim opencv_core opencv_imgproc)

# A session written by `wayword sim` must pass `wayword inspect`.
add_test(NAME wayword.sim.inspect
  COMMAND ${CMAKE_COMMAND} -DWAYWORD=$<TARGET_FILE:wayword> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sim_inspect
          -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_then_inspect.cmake)
set_tests_properties(wayword.sim.inspect PROPERTIES LABELS "sim;apps")
