# wayword_find_opencv(COMPONENTS core imgproc ... [OPTIONAL_COMPONENTS freetype ...])
# Optional modules that are missing simply leave no opencv_<module> target.
#
# Uses OpenCV's own package configuration when it is there (a host with
# libopencv-dev). The arm64 sysroot carries only the per-module -dev packages, which
# ship headers and libraries but not OpenCVConfig.cmake (that comes with the
# libopencv-dev meta package and its whole desktop stack), so there the modules are
# found directly and wrapped as the same opencv_<module> imported targets.
function(wayword_find_opencv)
  cmake_parse_arguments(ARG "" "" "COMPONENTS;OPTIONAL_COMPONENTS" ${ARGN})
  find_package(OpenCV 4.5 QUIET COMPONENTS ${ARG_COMPONENTS} OPTIONAL_COMPONENTS ${ARG_OPTIONAL_COMPONENTS})
  if(OpenCV_FOUND)
    message(STATUS "OpenCV ${OpenCV_VERSION} (package config): ${ARG_COMPONENTS} ${ARG_OPTIONAL_COMPONENTS}")
    return()
  endif()
  find_path(WAYWORD_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
  if(NOT WAYWORD_OPENCV_INCLUDE_DIR)
    message(FATAL_ERROR "OpenCV not found: install libopencv-dev (host) or run "
                        "toolchains/make-arm64-sysroot.sh (aarch64)")
  endif()
  foreach(component IN LISTS ARG_COMPONENTS ARG_OPTIONAL_COMPONENTS)
    if(TARGET opencv_${component})
      continue()
    endif()
    find_library(WAYWORD_OPENCV_${component}_LIBRARY opencv_${component})
    if(NOT WAYWORD_OPENCV_${component}_LIBRARY)
      if(component IN_LIST ARG_OPTIONAL_COMPONENTS)
        continue()
      endif()
      message(FATAL_ERROR "OpenCV module '${component}' not found (libopencv-${component}-dev)")
    endif()
    add_library(opencv_${component} SHARED IMPORTED GLOBAL)
    set_target_properties(opencv_${component} PROPERTIES
      IMPORTED_LOCATION "${WAYWORD_OPENCV_${component}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${WAYWORD_OPENCV_INCLUDE_DIR}")
  endforeach()
  message(STATUS "OpenCV (modules found directly in ${WAYWORD_OPENCV_INCLUDE_DIR}): ${ARG_COMPONENTS}")
endfunction()
