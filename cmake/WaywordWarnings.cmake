# wayword_set_warnings(target): the warning set every Wayword target builds with.
# Third-party headers (OpenCV, Eigen, GoogleTest) come in as SYSTEM includes through
# their imported targets, so -Werror applies to our code only.
function(wayword_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wconversion -Wsign-conversion -Wnull-dereference -Wdouble-promotion -Wformat=2
    -Wimplicit-fallthrough)
  if(WAYWORD_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
