# wayword::smoother: factor-graph datasets and solvers (Eigen). Work in progress:
# dataset readers and the 2D batch reference solver; the incremental smoother follows.
add_library(wayword_smoother src/dataset.cpp src/incremental_2d.cpp src/pose_graph_2d.cpp)
add_library(wayword::smoother ALIAS wayword_smoother)
target_include_directories(wayword_smoother PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wayword_smoother PUBLIC wayword::core Eigen3::Eigen)
wayword_set_warnings(wayword_smoother)
