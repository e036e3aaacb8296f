# The `wayword` command: one binary, git-style subcommands (apps/wayword/commands.h).
add_executable(wayword
  main.cpp
  command_line.cpp
  inspect_command.cpp
)
target_link_libraries(wayword PRIVATE wayword::hal wayword::core)
wayword_set_warnings(wayword)
