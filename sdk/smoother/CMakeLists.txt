# wayword::smoother: factor-graph variables, factors, the incremental square-root
# smoother (Eigen, SuiteSparse AMD for the ordering) and dataset readers.
find_path(WAYWORD_AMD_INCLUDE_DIR amd.h PATH_SUFFIXES suitesparse)
find_library(WAYWORD_AMD_LIBRARY amd)
if(NOT WAYWORD_AMD_INCLUDE_DIR OR NOT WAYWORD_AMD_LIBRARY)
  message(WARNING "SuiteSparse AMD (libsuitesparse-dev) not found: wayword::smoother is not built")
  return()
endif()
add_library(wayword_smoother
  src/dataset.cpp
  src/dataset_solver.cpp
  src/factors.cpp
  src/incremental_smoother.cpp
  src/odometry_composer.cpp
  src/pose_graph_2d.cpp
  src/square_root_information.cpp
  src/variables.cpp)
add_library(wayword::smoother ALIAS wayword_smoother)
target_include_directories(wayword_smoother PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(wayword_smoother SYSTEM PRIVATE ${WAYWORD_AMD_INCLUDE_DIR})
target_link_libraries(wayword_smoother PUBLIC wayword::core Eigen3::Eigen PRIVATE ${WAYWORD_AMD_LIBRARY})
wayword_set_warnings(wayword_smoother)
