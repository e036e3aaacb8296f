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
endif()
wayword_set_warnings(wayword)
if(TARGET wayword::smoother)
  target_sources(wayword PRIVATE smooth_command.cpp)
  target_link_libraries(wayword PRIVATE wayword::smoother)
  target_compile_definitions(wayword PRIVATE WAYWORD_HAVE_SMOOTHER)
endif()
if(TARGET wayword::pipeline)
  target_sources(wayword PRIVATE run_command.cpp run_evaluation.cpp svg_plot.cpp)
  target_link_libraries(wayword PRIVATE wayword::pipeline wayword::hal_sources)
  target_compile_definitions(wayword PRIVATE WAYWORD_HAVE_PIPELINE)
  if(TARGET wayword::pubsub)
    target_sources(wayword PRIVATE dds_sink.cpp companion_command.cpp)
    target_link_libraries(wayword PRIVATE wayword::pubsub)
    target_compile_definitions(wayword PRIVATE WAYWORD_HAVE_PUBSUB)
  endif()
endif()
