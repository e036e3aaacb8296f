cmake_minimum_required(VERSION 3.25)
project(wayword VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "On-device text-landmark navigation SDK")

# Options carry the WAYWORD_ prefix and are passed to code through the targets
# that need them, never through global definitions.
option(WAYWORD_WERROR "Treat compiler warnings as errors" OFF)
option(WAYWORD_BUILD_TESTS "Build the GoogleTest suites" ON)
option(WAYWORD_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(WAYWORD_BUILD_APPS "Build the wayword command" ON)
set(WAYWORD_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address' (ASan+UBSan) or 'thread'")
set_property(CACHE WAYWORD_SANITIZE PROPERTY STRINGS "" address thread)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(WaywordWarnings)
include(WaywordSanitizers)

find_program(WAYWORD_CCACHE ccache)
if(WAYWORD_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${WAYWORD_CCACHE})
endif()

find_package(Threads REQUIRED)
# The HAL decodes images and reads calibration through OpenCV; only the modules it
# needs are asked for so that a minimal sysroot (aarch64) suffices.
include(WaywordFindOpenCV)
wayword_find_opencv(COMPONENTS core imgproc imgcodecs OPTIONAL_COMPONENTS freetype calib3d text features2d objdetect)
find_package(Eigen3 3.3 NO_MODULE)

add_subdirectory(sdk)
add_subdirectory(hal)
add_subdirectory(sdk/pubsub)
# The pipeline joins the SDK's components to the HAL's sources.
if(TARGET wayword::mapping)
  add_subdirectory(sdk/pipeline)
endif()
if(WAYWORD_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(WAYWORD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
