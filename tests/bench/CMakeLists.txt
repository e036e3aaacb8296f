find_package(benchmark REQUIRED)

# Benchmarks are programs, not tests: run them by hand (docs/BENCHMARKS.md).
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE wayword::core benchmark::benchmark)
wayword_set_warnings(bench_core)

add_executable(bench_replay bench_replay.cpp)
target_link_libraries(bench_replay PRIVATE wayword::hal opencv_core opencv_imgcodecs benchmark::benchmark)
wayword_set_warnings(bench_replay)

if(WAYWORD_HAVE_SIM)
  add_executable(bench_sim bench_sim.cpp)
  target_link_libraries(bench_sim PRIVATE wayword::hal_sim benchmark::benchmark)
  wayword_set_warnings(bench_sim)
endif()

# The smoother against Ceres (Debian libceres-dev), when both are there.
find_package(Ceres QUIET)
if(TARGET wayword::smoother AND Ceres_FOUND)
  add_executable(bench_smoother bench_smoother.cpp)
  target_link_libraries(bench_smoother PRIVATE wayword::smoother Ceres::ceres)
  wayword_set_warnings(bench_smoother)
endif()

# The text spotter's stages and proposal recall on a session (tests/bench/bench_textspot.cpp).
add_executable(bench_textspot bench_textspot.cpp)
target_link_libraries(bench_textspot PRIVATE wayword::textspot opencv_core opencv_imgproc opencv_imgcodecs)
if(TARGET wayword::pipeline)
  target_link_libraries(bench_textspot PRIVATE wayword::pipeline)
  target_compile_definitions(bench_textspot PRIVATE WAYWORD_BENCH_RECTIFY)
endif()
wayword_set_warnings(bench_textspot)

# The spotter against cv::text's ER pipeline and whole-frame Tesseract (the issue's peers),
# where OpenCV's text module (libopencv-contrib-dev) and libtesseract-dev are.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(WAYWORD_BENCH_TESSERACT QUIET IMPORTED_TARGET tesseract)
endif()
if(TARGET opencv_text AND WAYWORD_BENCH_TESSERACT_FOUND)
  add_executable(bench_textspot_peers bench_textspot_peers.cpp)
  target_link_libraries(bench_textspot_peers PRIVATE wayword::textspot opencv_core opencv_imgproc opencv_imgcodecs opencv_text
                        PkgConfig::WAYWORD_BENCH_TESSERACT)
  if(TARGET wayword::pipeline)
    target_link_libraries(bench_textspot_peers PRIVATE wayword::pipeline)
    target_compile_definitions(bench_textspot_peers PRIVATE WAYWORD_BENCH_RECTIFY)
  endif()
  wayword_set_warnings(bench_textspot_peers)
endif()

# Both decoders on the papers' real word crops (tests/bench/bench_decoders.cpp).
add_executable(bench_decoders bench_decoders.cpp)
target_link_libraries(bench_decoders PRIVATE wayword::textspot opencv_core opencv_imgcodecs)
wayword_set_warnings(bench_decoders)

# The decoder's nearest-model search against one dot product a model (tests/bench/bench_model_bank.cpp).
add_executable(bench_model_bank bench_model_bank.cpp)
target_link_libraries(bench_model_bank PRIVATE wayword::textspot benchmark::benchmark)
target_include_directories(bench_model_bank PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
wayword_set_warnings(bench_model_bank)

# The decoder's near-miss verifier against OpenCV's HOGDescriptor (tests/bench/bench_verifier.cpp).
if(TARGET opencv_objdetect)
  add_executable(bench_verifier bench_verifier.cpp)
  target_link_libraries(bench_verifier PRIVATE wayword::textspot opencv_core opencv_imgproc opencv_objdetect benchmark::benchmark)
  wayword_set_warnings(bench_verifier)
endif()
