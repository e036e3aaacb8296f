# Command-level tests of `wayword`: exit status and messages as a user sees them.
set(tiny ${CMAKE_CURRENT_SOURCE_DIR}/../data/tiny_replay)

add_test(NAME wayword.help COMMAND wayword --help)
set_tests_properties(wayword.help PROPERTIES PASS_REGULAR_EXPRESSION "inspect")

add_test(NAME wayword.unknown_command COMMAND wayword frobnicate)
set_tests_properties(wayword.unknown_command PROPERTIES WILL_FAIL TRUE)

add_test(NAME wayword.inspect.help COMMAND wayword inspect --help)
set_tests_properties(wayword.inspect.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: wayword inspect")

add_test(NAME wayword.inspect.tiny_replay COMMAND wayword inspect ${tiny})
set_tests_properties(wayword.inspect.tiny_replay PROPERTIES
  PASS_REGULAR_EXPRESSION "rgb +10 +5\\.00.*depth +10 .*odometry +60 +30\\.00.*imu +400 +200\\.00.*valid \\(20 images decoded")

add_test(NAME wayword.inspect.no_decode COMMAND wayword inspect --no-decode ${tiny})
set_tests_properties(wayword.inspect.no_decode PROPERTIES PASS_REGULAR_EXPRESSION "valid \\(text files checked")

add_test(NAME wayword.inspect.missing_dir COMMAND wayword inspect /nonexistent/replay)
set_tests_properties(wayword.inspect.missing_dir PROPERTIES WILL_FAIL TRUE)

add_test(NAME wayword.inspect.bad_option COMMAND wayword inspect --frobnicate ${tiny})
set_tests_properties(wayword.inspect.bad_option PROPERTIES WILL_FAIL TRUE)

# A broken replay: exit status 1 and a message naming file and line.
add_test(NAME wayword.inspect.broken_replay
  COMMAND ${CMAKE_COMMAND} -DWAYWORD=$<TARGET_FILE:wayword> -DSOURCE=${tiny}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/broken_replay
          -P ${CMAKE_CURRENT_SOURCE_DIR}/inspect_broken_replay.cmake)

set_tests_properties(wayword.help wayword.unknown_command wayword.inspect.help
  wayword.inspect.tiny_replay wayword.inspect.no_decode wayword.inspect.missing_dir
  wayword.inspect.bad_option PROPERTIES LABELS "portable;apps")
# Runs the binary from a CMake script, so not through the cross-compiling emulator.
set_tests_properties(wayword.inspect.broken_replay PROPERTIES LABELS "apps")
