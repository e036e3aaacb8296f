# The `wayword` command: one binary, git-style subcommands (apps/wayword/commands.h).
add_executable(wayword
  main.cpp
  command_line.cpp
  result_format.cpp
  run_labels.cpp
  inspect_command.cpp
  spot_command.cpp
  train_command.cpp
)
target_link_libraries(wayword PRIVATE wayword::hal wayword::textspot wayword::core opencv_imgproc opencv_imgcodecs)
if(WAYWORD_HAVE_SIM)
  target_sources(wayword PRIVATE sim_command.cpp)
  target_link_libraries(wayword PRIVATE wayword::hal_sim opencv_imgproc opencv_imgcodecs)
  target_compile_definitions(wayword PRIVATE WAYWORD_HAVE_SIM)
  # What a rendered session depends on: the simulator, the recorder and replay format
  # (wayword::hal), wayword::core, this command and the build's settings. Their
  # fingerprint (`wayword sim --fingerprint`) changes only when they do, so scripts
  # re-render a session only then (the binary's own hash changes with any component).
  file(GLOB_RECURSE wayword_sim_inputs LIST_DIRECTORIES false CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/hal/*.cpp ${PROJECT_SOURCE_DIR}/hal/*.h ${PROJECT_SOURCE_DIR}/hal/*.txt
    ${PROJECT_SOURCE_DIR}/sdk/core/*.cpp ${PROJECT_SOURCE_DIR}/sdk/core/*.h ${PROJECT_SOURCE_DIR}/sdk/core/*.txt)
  list(SORT wayword_sim_inputs)
  list(APPEND wayword_sim_inputs ${CMAKE_CURRENT_SOURCE_DIR}/sim_command.cpp)
  string(TOUPPER "${CMAKE_BUILD_TYPE}" wayword_build_type)
  string(JOIN "\n" wayword_sim_list
    "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${wayword_build_type}} ${CMAKE_SYSTEM_PROCESSOR}"
    ${wayword_sim_inputs})
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/sim_inputs.txt CONTENT "${wayword_sim_list}\n")
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/sim_fingerprint.h
    COMMAND ${CMAKE_COMMAND} -DLIST=${CMAKE_CURRENT_BINARY_DIR}/sim_inputs.txt
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/sim_fingerprint.h -DNAME=WAYWORD_SIM_FINGERPRINT -DROOT=${PROJECT_SOURCE_DIR}
      -P ${PROJECT_SOURCE_DIR}/cmake/WaywordSourceFingerprint.cmake
    DEPENDS ${wayword_sim_inputs} ${CMAKE_CURRENT_BINARY_DIR}/sim_inputs.txt ${PROJECT_SOURCE_DIR}/cmake/WaywordSourceFingerprint.cmake
    COMMENT "Fingerprinting the simulator's sources"
    VERBATIM)
  target_sources(wayword PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/sim_fingerprint.h)
  target_include_directories(wayword PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
endif()
wayword_set_warnings(wayword)
if(TARGET wayword::smoother)
  target_sources(wayword PRIVATE smooth_command.cpp)
  target_link_libraries(wayword PRIVATE wayword::smoother)
  target_compile_definitions(wayword PRIVATE WAYWORD_HAVE_SMOOTHER)
endif()
if(TARGET wayword::pipeline)
  target_sources(wayword PRIVATE run_command.cpp run_evaluation.cpp run_spotting.cpp svg_plot.cpp)
  target_link_libraries(wayword PRIVATE wayword::pipeline wayword::hal_sources)
  target_compile_definitions(wayword PRIVATE WAYWORD_HAVE_PIPELINE)
  if(TARGET wayword::pubsub)
    target_sources(wayword PRIVATE dds_sink.cpp companion_command.cpp)
    target_link_libraries(wayword PRIVATE wayword::pubsub)
    target_compile_definitions(wayword PRIVATE WAYWORD_HAVE_PUBSUB)
  endif()
endif()
