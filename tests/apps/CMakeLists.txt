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

if(TARGET wayword::smoother)
  set(square ${CMAKE_CURRENT_SOURCE_DIR}/../data/square_loop.txt)
  add_test(NAME wayword.smooth.help COMMAND wayword smooth --help)
  set_tests_properties(wayword.smooth.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: wayword smooth")
  add_test(NAME wayword.smooth.incremental COMMAND wayword smooth ${square} --out ${CMAKE_CURRENT_BINARY_DIR}/square.g2o)
  set_tests_properties(wayword.smooth.incremental PROPERTIES
    PASS_REGULAR_EXPRESSION "2D, 4 poses, 1 landmarks, 6 measurements.*incremental: final chi2 [0-9.e-]+, .*\\(3 steps\\)")
  # 3D: a square loop of EDGE3 records, solved and written as VERTEX_SE3:QUAT.
  add_test(NAME wayword.smooth.three_d COMMAND wayword smooth ${CMAKE_CURRENT_SOURCE_DIR}/../data/square_loop_3d.txt
    --out ${CMAKE_CURRENT_BINARY_DIR}/square3d.g2o --stats ${CMAKE_CURRENT_BINARY_DIR}/square3d.json)
  set_tests_properties(wayword.smooth.three_d PROPERTIES
    PASS_REGULAR_EXPRESSION "3D, 4 poses, 0 landmarks, 4 measurements.*incremental: final chi2 0\\.0[0-9]+")
  add_test(NAME wayword.smooth.bad_option COMMAND wayword smooth ${square} --relinearize-every many)
  set_tests_properties(wayword.smooth.bad_option PROPERTIES WILL_FAIL TRUE)
  add_test(NAME wayword.smooth.batch COMMAND wayword smooth ${square} --batch)
  set_tests_properties(wayword.smooth.batch PROPERTIES PASS_REGULAR_EXPRESSION "batch: final chi2")
  add_test(NAME wayword.smooth.missing COMMAND wayword smooth /nonexistent.g2o)
  set_tests_properties(wayword.smooth.missing PROPERTIES WILL_FAIL TRUE)
  set_tests_properties(wayword.smooth.help wayword.smooth.incremental wayword.smooth.batch wayword.smooth.missing
    wayword.smooth.three_d wayword.smooth.bad_option PROPERTIES LABELS "apps")
endif()

# wayword spot / decode: the text spotter as a user runs it.
add_test(NAME wayword.spot.help COMMAND wayword spot --help)
set_tests_properties(wayword.spot.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: wayword spot")
add_test(NAME wayword.spot.no_arguments COMMAND wayword spot)
set_tests_properties(wayword.spot.no_arguments PROPERTIES WILL_FAIL TRUE)
add_test(NAME wayword.spot.tiny_replay COMMAND wayword spot ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/spot_tiny
  --lexicon ${CMAKE_CURRENT_SOURCE_DIR}/../data/spot_lexicon.txt)
set_tests_properties(wayword.spot.tiny_replay PROPERTIES PASS_REGULAR_EXPRESSION "spot: 10 frames, [0-9]+ words accepted")
# A real scene image larger than 1280x720 (1280x960): spot sizes itself for the images.
set(scene ${PROJECT_SOURCE_DIR}/../shared/data/scenetext/opencv_contrib_text_samples/scenetext02.jpg)
add_test(NAME wayword.spot.large_image COMMAND sh -c "[ -f '${scene}' ] || { echo 'skipped: ${scene} absent (shared data)'; exit 77; }; \
  exec '$<TARGET_FILE:wayword>' spot --lexicon '${CMAKE_CURRENT_SOURCE_DIR}/../data/spot_lexicon.txt' '${scene}'")
set_tests_properties(wayword.spot.large_image PROPERTIES SKIP_RETURN_CODE 77 LABELS "apps")
add_test(NAME wayword.spot.replay_without_out COMMAND wayword spot ${tiny})
set_tests_properties(wayword.spot.replay_without_out PROPERTIES WILL_FAIL TRUE)
add_test(NAME wayword.decode.help COMMAND wayword decode --help)
set_tests_properties(wayword.decode.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: wayword decode")
add_test(NAME wayword.decode.missing_lexicon COMMAND wayword decode --lexicon /nonexistent/lexicon.txt crop.png)
set_tests_properties(wayword.decode.missing_lexicon PROPERTIES WILL_FAIL TRUE)
add_test(NAME wayword.decode.bad_max_models COMMAND wayword decode --lexicon ${CMAKE_CURRENT_SOURCE_DIR}/../data/spot_lexicon.txt --max-models 0 crop.png)
set_tests_properties(wayword.decode.bad_max_models PROPERTIES PASS_REGULAR_EXPRESSION "--max-models takes a whole number from 1 to 65536")
add_test(NAME wayword.spot.bad_max_models COMMAND wayword spot ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/spot_bad_models --max-models 2.5)
set_tests_properties(wayword.spot.bad_max_models PROPERTIES PASS_REGULAR_EXPRESSION "--max-models takes a whole number from 1 to 65536")
# Region proposals (Algorithm 2) on the tiny replay's walls; an unknown source is refused by name.
add_test(NAME wayword.spot.regions COMMAND wayword spot ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/spot_regions
  --lexicon ${CMAKE_CURRENT_SOURCE_DIR}/../data/spot_lexicon.txt --proposals regions)
set_tests_properties(wayword.spot.regions PROPERTIES PASS_REGULAR_EXPRESSION "spot: 10 frames, [0-9]+ words accepted, [0-9.]+ proposals per frame")
add_test(NAME wayword.spot.bad_proposals COMMAND wayword spot ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/spot_bad --proposals windows)
set_tests_properties(wayword.spot.bad_proposals PROPERTIES PASS_REGULAR_EXPRESSION "--proposals 'windows' is not junctions, regions or both")
set_tests_properties(wayword.spot.help wayword.spot.no_arguments wayword.spot.tiny_replay wayword.spot.replay_without_out
  wayword.spot.regions wayword.spot.bad_proposals wayword.decode.help wayword.decode.missing_lexicon wayword.decode.bad_max_models
  wayword.spot.bad_max_models PROPERTIES LABELS "apps")
if(TARGET wayword::pipeline)
  # Walls assumed where the depth shows none (the tiny replay's frames go through them); a bad list refused by item.
  add_test(NAME wayword.spot.assumed_walls COMMAND wayword spot ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/spot_assumed --assume-walls 0,60)
  set_tests_properties(wayword.spot.assumed_walls PROPERTIES PASS_REGULAR_EXPRESSION "spot: 10 frames, [0-9]+ words accepted")
  add_test(NAME wayword.spot.no_assumed_walls COMMAND wayword spot ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/spot_no_assumed --assume-walls none)
  set_tests_properties(wayword.spot.no_assumed_walls PROPERTIES PASS_REGULAR_EXPRESSION "spot: 10 frames, [0-9]+ words accepted")
  add_test(NAME wayword.spot.bad_assumed_walls COMMAND wayword spot ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/spot_assumed_bad --assume-walls 95)
  set_tests_properties(wayword.spot.bad_assumed_walls PROPERTIES PASS_REGULAR_EXPRESSION "--assume-walls: assumed walls '95': 95 is outside -80..80 degrees")
  add_test(NAME wayword.spot.assumed_walls_on_images COMMAND wayword spot --lexicon ${CMAKE_CURRENT_SOURCE_DIR}/../data/spot_lexicon.txt
           --assume-walls 0 ${CMAKE_CURRENT_SOURCE_DIR}/../data/spot_lexicon.txt)
  set_tests_properties(wayword.spot.assumed_walls_on_images PROPERTIES PASS_REGULAR_EXPRESSION "--assume-walls needs a replay directory")
  set_tests_properties(wayword.spot.assumed_walls wayword.spot.no_assumed_walls wayword.spot.bad_assumed_walls wayword.spot.assumed_walls_on_images
    PROPERTIES LABELS "apps")
  # The motion deblur's exposure: a replay's VIO gives the streak, images have none; a bad one is refused.
  add_test(NAME wayword.spot.bad_exposure COMMAND wayword spot ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/spot_bad_exposure --exposure-ms -2)
  set_tests_properties(wayword.spot.bad_exposure PROPERTIES PASS_REGULAR_EXPRESSION "--exposure-ms takes milliseconds from 0 to 1000" LABELS "apps")
  add_test(NAME wayword.spot.exposure_on_images COMMAND wayword spot --lexicon ${CMAKE_CURRENT_SOURCE_DIR}/../data/spot_lexicon.txt
           --exposure-ms 12 ${CMAKE_CURRENT_SOURCE_DIR}/../data/spot_lexicon.txt)
  set_tests_properties(wayword.spot.exposure_on_images PROPERTIES PASS_REGULAR_EXPRESSION "--exposure-ms needs a replay directory" LABELS "apps")
  add_test(NAME wayword.train.bad_exposure COMMAND wayword train ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/tiny_models_bad.txt --exposure-ms 2000)
  set_tests_properties(wayword.train.bad_exposure PROPERTIES PASS_REGULAR_EXPRESSION "--exposure-ms takes milliseconds from 0 to 1000" LABELS "apps")
  # stats.json counts the windows rectified, on assumed walls, and those without a wall by reason.
  add_test(NAME wayword.spot.stats_walls COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_CURRENT_BINARY_DIR}/spot_assumed/stats.json)
  set_tests_properties(wayword.spot.stats_walls PROPERTIES DEPENDS wayword.spot.assumed_walls LABELS "apps" PASS_REGULAR_EXPRESSION
    "\"windows_rectified\": [0-9]+,.*\"windows_on_assumed_walls\": [0-9]+,.*\"windows_without_wall\": {\"no_depth_frame\": [0-9]+, \"no_depth\": [0-9]+, \"depth_edge\": [0-9]+, \"ray_misses_the_surface\": [0-9]+, \"no_plane\": [0-9]+, \"footprint_does_not_fit\": [0-9]+}.*\"frames_deblurred\": [0-9]+,.*\"deblur\"")
endif()

if(TARGET wayword::pipeline AND WAYWORD_HAVE_SIM)
  add_test(NAME wayword.run.help COMMAND wayword run --help)
  set_tests_properties(wayword.run.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: wayword run")
  # Twelve seconds of the simulated walk through all four stages; every result file written.
  # Without DDS the same checks on five seconds: what differs is only the publisher's status.
  add_test(NAME wayword.run.sim
    COMMAND ${CMAKE_COMMAND} -DWAYWORD=$<TARGET_FILE:wayword> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/run_sim
            -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/../data -P ${CMAKE_CURRENT_SOURCE_DIR}/run_sim.cmake)
  add_test(NAME wayword.run.dds_unavailable
    COMMAND ${CMAKE_COMMAND} -DWAYWORD=$<TARGET_FILE:wayword> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/run_no_dds
            -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/../data -DDDS_BROKEN=ON -DDURATION=5 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_sim.cmake)
  add_test(NAME wayword.sim.train_squeezed
    COMMAND ${CMAKE_COMMAND} -DWAYWORD=$<TARGET_FILE:wayword> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/train_sim -P ${CMAKE_CURRENT_SOURCE_DIR}/train_sim.cmake)
  set_tests_properties(wayword.sim.train_squeezed PROPERTIES LABELS "apps" TIMEOUT 120)
  add_test(NAME wayword.run.bad_config COMMAND wayword run sim:duration=1 --out ${CMAKE_CURRENT_BINARY_DIR}/run_bad
           --config ${CMAKE_CURRENT_SOURCE_DIR}/../data/bad_pipeline.yaml)
  set_tests_properties(wayword.run.bad_config PROPERTIES PASS_REGULAR_EXPRESSION "bad_pipeline.yaml: unknown key 'mapper.gate'")
  add_test(NAME wayword.run.no_source COMMAND wayword run /nonexistent/replay --out ${CMAKE_CURRENT_BINARY_DIR}/run_none)
  set_tests_properties(wayword.run.no_source PROPERTIES WILL_FAIL TRUE)
  # The pipeline on region proposals (VIO gravity to the scene priors); an unknown source refused by name.
  add_test(NAME wayword.run.regions COMMAND wayword run sim:duration=4 --out ${CMAKE_CURRENT_BINARY_DIR}/run_regions --proposals regions)
  set_tests_properties(wayword.run.regions PROPERTIES PASS_REGULAR_EXPRESSION "run: [0-9]+ frames in [0-9.]+ s")
  add_test(NAME wayword.run.bad_proposals COMMAND wayword run sim:duration=1 --out ${CMAKE_CURRENT_BINARY_DIR}/run_bad_proposals --proposals windows)
  set_tests_properties(wayword.run.bad_proposals PROPERTIES PASS_REGULAR_EXPRESSION "spotter.proposals: 'windows' is not junctions, regions or both")
  add_test(NAME wayword.run.bad_assumed_walls COMMAND wayword run sim:duration=1 --out ${CMAKE_CURRENT_BINARY_DIR}/run_bad_walls --assume-walls 0,x)
  set_tests_properties(wayword.run.bad_assumed_walls PROPERTIES PASS_REGULAR_EXPRESSION "spotter.assumed_walls: assumed walls '0,x': 'x' is not a number of degrees")
  set_tests_properties(wayword.run.help wayword.run.sim wayword.run.bad_config wayword.run.no_source wayword.run.regions
    wayword.run.bad_proposals wayword.run.bad_assumed_walls PROPERTIES LABELS "apps")
  set_tests_properties(wayword.run.dds_unavailable PROPERTIES LABELS "apps")
endif()

if(TARGET wayword::pipeline AND TARGET wayword::pubsub AND WAYWORD_HAVE_SIM)
  add_test(NAME wayword.companion.help COMMAND wayword companion --help)
  set_tests_properties(wayword.companion.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: wayword companion")
  add_test(NAME wayword.run.with_companion
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_with_companion.sh $<TARGET_FILE:wayword> ${CMAKE_CURRENT_SOURCE_DIR}/../data
            ${CMAKE_CURRENT_BINARY_DIR}/run_with_companion)
  set_tests_properties(wayword.companion.help wayword.run.with_companion PROPERTIES LABELS "apps" TIMEOUT 300)
endif()

# The reader of a run's map for `wayword train --labels` (an app source, tested as a unit).
wayword_add_gtest(run_labels_test LABEL portable
  SOURCES run_labels_test.cpp ${PROJECT_SOURCE_DIR}/apps/wayword/run_labels.cpp
  LIBRARIES wayword::hal wayword::core)
target_include_directories(run_labels_test PRIVATE ${PROJECT_SOURCE_DIR}/apps/wayword)

# The run's word spotting scored against the true words (an app source, tested as a unit).
wayword_add_gtest(run_spotting_test LABEL portable
  SOURCES run_spotting_test.cpp ${PROJECT_SOURCE_DIR}/apps/wayword/run_spotting.cpp
  LIBRARIES wayword::hal wayword::core)
target_include_directories(run_spotting_test PRIVATE ${PROJECT_SOURCE_DIR}/apps/wayword)

# The run's evaluation against ground truth (an app source, tested as a unit).
if(TARGET wayword::pipeline)
  wayword_add_gtest(run_evaluation_test LABEL apps
    SOURCES run_evaluation_test.cpp ${PROJECT_SOURCE_DIR}/apps/wayword/run_evaluation.cpp
    LIBRARIES wayword::pipeline wayword::mapping wayword::hal wayword::core)
  target_include_directories(run_evaluation_test PRIVATE ${PROJECT_SOURCE_DIR}/apps/wayword)
endif()

# wayword train on the tiny replay writes a model file the spotter then loads; a
# missing model file is an error naming it.
add_test(NAME wayword.train.tiny COMMAND wayword train ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/tiny_models.txt --every 1)
set_tests_properties(wayword.train.tiny PROPERTIES PASS_REGULAR_EXPRESSION "train: 10 frames, [0-9]+ models learned" FIXTURES_SETUP tiny_models LABELS "apps")
add_test(NAME wayword.spot.models_missing COMMAND wayword spot ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/spot_nomodels
         --models /nonexistent/models.txt)
set_tests_properties(wayword.spot.models_missing PROPERTIES PASS_REGULAR_EXPRESSION "/nonexistent/models.txt: cannot open" LABELS "apps")
# Models past --max-models are counted, on stderr and in stats.json, not lost unsaid.
add_test(NAME wayword.spot.models_not_kept COMMAND wayword spot ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/spot_capped
         --models ${CMAKE_CURRENT_SOURCE_DIR}/../data/and_models.txt --max-models 1)
set_tests_properties(wayword.spot.models_not_kept PROPERTIES FIXTURES_SETUP spot_capped LABELS "apps"
  PASS_REGULAR_EXPRESSION "and_models.txt: 2 models not kept: their word had more than 1 ")
add_test(NAME wayword.spot.stats_models_not_kept COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_CURRENT_BINARY_DIR}/spot_capped/stats.json)
set_tests_properties(wayword.spot.stats_models_not_kept PROPERTIES FIXTURES_REQUIRED spot_capped LABELS "apps"
  PASS_REGULAR_EXPRESSION "\"models_not_kept\": 2,")
# Squeezed crops (grazing views) are learned unless --squeeze none; bad shares and letter counts are refused.
add_test(NAME wayword.train.no_squeeze COMMAND wayword train ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/tiny_models_unsqueezed.txt --every 1 --squeeze none)
set_tests_properties(wayword.train.no_squeeze PROPERTIES PASS_REGULAR_EXPRESSION "train: 10 frames, [0-9]+ models learned \\(0 of them from squeezed crops" LABELS "apps")
add_test(NAME wayword.train.bad_squeeze COMMAND wayword train ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/tiny_models_bad.txt --squeeze 0.25,1.5)
set_tests_properties(wayword.train.bad_squeeze PROPERTIES PASS_REGULAR_EXPRESSION "--squeeze: '1.5' is not a share of the width between 0 and 1" LABELS "apps")
add_test(NAME wayword.train.bad_squeeze_letters COMMAND wayword train ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/tiny_models_bad.txt --squeeze-letters 2.5)
set_tests_properties(wayword.train.bad_squeeze_letters PROPERTIES PASS_REGULAR_EXPRESSION "--squeeze-letters takes a whole number of letters" LABELS "apps")
add_test(NAME wayword.train.bad_max_models COMMAND wayword train ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/tiny_models_bad.txt --max-models -3)
set_tests_properties(wayword.train.bad_max_models PROPERTIES PASS_REGULAR_EXPRESSION "--max-models takes a whole number from 0 \\(keep all\\) to 65536" LABELS "apps")
# Several sessions are learned from in turn (here the tiny replay twice: twice the frames).
add_test(NAME wayword.train.two_sessions COMMAND wayword train ${tiny} ${tiny} --out ${CMAKE_CURRENT_BINARY_DIR}/tiny_models_twice.txt --every 1)
set_tests_properties(wayword.train.two_sessions PROPERTIES PASS_REGULAR_EXPRESSION "train: 20 frames, [0-9]+ models learned" LABELS "apps")
# Labels from a run's map instead of words.txt (tests/data/tiny_run: FOUR read in the first
# frame and mapped, AND read without depth); one run directory per session; a missing one named.
add_test(NAME wayword.train.labels COMMAND wayword train ${tiny} --labels ${CMAKE_CURRENT_SOURCE_DIR}/../data/tiny_run
         --out ${CMAKE_CURRENT_BINARY_DIR}/tiny_models_labels.txt --every 1 --min-readings 3)
set_tests_properties(wayword.train.labels PROPERTIES PASS_REGULAR_EXPRESSION "1 of its 2 readings, on 1 signs \\(1 not kept by the map.*train: 10 frames" LABELS "apps")
add_test(NAME wayword.train.labels_per_session COMMAND wayword train ${tiny} ${tiny} --labels ${CMAKE_CURRENT_SOURCE_DIR}/../data/tiny_run
         --out ${CMAKE_CURRENT_BINARY_DIR}/tiny_models_labels2.txt)
set_tests_properties(wayword.train.labels_per_session PROPERTIES PASS_REGULAR_EXPRESSION "--labels names 1 run directories for 2 sessions" LABELS "apps")
add_test(NAME wayword.train.labels_other_session COMMAND wayword train ${CMAKE_CURRENT_SOURCE_DIR}/../data/tiny_replay --labels ${CMAKE_CURRENT_BINARY_DIR}/other_run
         --out ${CMAKE_CURRENT_BINARY_DIR}/tiny_models_labels4.txt --min-readings 1)
set_tests_properties(wayword.train.labels_other_session PROPERTIES PASS_REGULAR_EXPRESSION "no reading of .*other_run is at a frame of" LABELS "apps"
  FIXTURES_REQUIRED other_run)
add_test(NAME wayword.train.labels_other_session_setup COMMAND ${CMAKE_COMMAND} -DFROM=${CMAKE_CURRENT_SOURCE_DIR}/../data/tiny_run
         -DTO=${CMAKE_CURRENT_BINARY_DIR}/other_run -P ${CMAKE_CURRENT_SOURCE_DIR}/shift_run_times.cmake)
set_tests_properties(wayword.train.labels_other_session_setup PROPERTIES FIXTURES_SETUP other_run LABELS "apps")
add_test(NAME wayword.train.labels_missing COMMAND wayword train ${tiny} --labels /nonexistent/run --out ${CMAKE_CURRENT_BINARY_DIR}/tiny_models_labels3.txt)
set_tests_properties(wayword.train.labels_missing PROPERTIES PASS_REGULAR_EXPRESSION "/nonexistent/run/landmarks.txt: cannot open" LABELS "apps")
# decode takes the models train wrote (the tiny replay's lexicon; the crop: a frame of it), and names a missing file.
add_test(NAME wayword.decode.models COMMAND wayword decode --lexicon ${tiny}/lexicon.txt --models ${CMAKE_CURRENT_BINARY_DIR}/tiny_models.txt
         ${tiny}/rgb/1305031102.175304.png)
set_tests_properties(wayword.decode.models PROPERTIES PASS_REGULAR_EXPRESSION "1305031102.175304.png [A-Z-]+ [0-9.]+" FIXTURES_REQUIRED tiny_models LABELS "apps")
add_test(NAME wayword.decode.models_missing COMMAND wayword decode --lexicon ${tiny}/lexicon.txt --models /nonexistent/models.txt
         ${tiny}/rgb/1305031102.175304.png)
set_tests_properties(wayword.decode.models_missing PROPERTIES PASS_REGULAR_EXPRESSION "/nonexistent/models.txt: cannot open" LABELS "apps")

# The models script's arguments (rendering and training walks is the demo's and the
# benchmarks' work, minutes long): its help, and a walk count it refuses by name.
add_test(NAME toolchains.train_models.help COMMAND ${PROJECT_SOURCE_DIR}/toolchains/train-models.sh --help)
set_tests_properties(toolchains.train_models.help PROPERTIES PASS_REGULAR_EXPRESSION "train-models.sh \\[--walks N\\]" LABELS "apps")
add_test(NAME toolchains.train_models.bad_walks COMMAND ${PROJECT_SOURCE_DIR}/toolchains/train-models.sh --walks 40)
set_tests_properties(toolchains.train_models.bad_walks PROPERTIES PASS_REGULAR_EXPRESSION "--walks must be 1-16, not '40'" LABELS "apps")

# The simulator's fingerprint, which stamps rendered sessions (toolchains/session-stamps.sh): 16 hex digits, nothing else.
if(TARGET wayword::hal_sim)
  add_test(NAME wayword.sim.fingerprint COMMAND wayword sim --fingerprint)
  set_tests_properties(wayword.sim.fingerprint PROPERTIES PASS_REGULAR_EXPRESSION "^[0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f]\n$" LABELS "apps")
endif()
