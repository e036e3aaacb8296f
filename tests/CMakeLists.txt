find_package(GTest REQUIRED)
include(GoogleTest)

# Tests of wayword::core, wayword::hal and wayword::smoother carry the label "portable": they are the
# ones the aarch64 preset runs under qemu.
add_library(wayword_test_support STATIC support/allocation_counter.cpp support/temp_dir.cpp)
target_include_directories(wayword_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(wayword_test_support PUBLIC GTest::gtest wayword::core)
target_compile_definitions(wayword_test_support PUBLIC
  WAYWORD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  WAYWORD_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
wayword_set_warnings(wayword_test_support)

# wayword_add_gtest(NAME LABEL label SOURCES ... LIBRARIES ...)
function(wayword_add_gtest name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} wayword_test_support GTest::gtest_main)
  wayword_set_warnings(${name})
  # One label: gtest_discover_tests flattens a list given in PROPERTIES.
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 120)
endfunction()

add_subdirectory(core)
add_subdirectory(hal)
add_subdirectory(sources)
if(TARGET wayword::smoother)
  add_subdirectory(smoother)
  add_subdirectory(geometry)
  add_subdirectory(mapping)
endif()
if(TARGET wayword::pipeline)
  add_subdirectory(pipeline)
endif()
add_subdirectory(textspot)
if(WAYWORD_HAVE_SIM)
  add_subdirectory(sim)
endif()
if(WAYWORD_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(WAYWORD_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
