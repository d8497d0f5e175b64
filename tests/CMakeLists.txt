find_package(Catch2 2 REQUIRED)
include(Catch)

file(GLOB SENSABLE_TEST_SHADERS CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.comp" "${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.vert"
  "${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.frag")
sensable_embed_shaders(sensable_test_shaders
  TABLE_FUNCTION testShaders
  INCLUDE_DIR "${PROJECT_SOURCE_DIR}/compute_shaders/include"
  SOURCES ${SENSABLE_TEST_SHADERS})

add_executable(sensable_tests
  support/files.cpp
  support/gpu_test.cpp
  support/images.cpp
  support/tracker_run.cpp
  fuzz/fuzz_parsers.cpp
  test_access_probe.cpp
  test_acquisition.cpp
  test_bench_run.cpp
  test_cli_errors.cpp
  test_device_faults.cpp
  test_edge_model.cpp
  test_edge_search.cpp
  test_eval.cpp
  test_frame_graph.cpp
  test_frontend_canny.cpp
  test_frontend_convert.cpp
  test_fuzz_inputs.cpp
  test_gpu.cpp
  test_flat_hash_map.cpp
  test_footstep_planner.cpp
  test_obstacle_tracker.cpp
  test_perception_maps.cpp
  test_overhead.cpp
  test_init.cpp
  test_initializer.cpp
  test_head_servo.cpp
  test_inputs.cpp
  test_maps.cpp
  test_model_views.cpp
  test_models.cpp
  test_pass_forms.cpp
  test_plots.cpp
  test_projection.cpp
  test_robots.cpp
  test_renderer.cpp
  test_scene_height_map.cpp
  test_scenes.cpp
  test_step_judge.cpp
  test_suite.cpp
  test_sequences.cpp
  test_sift.cpp
  test_soak.cpp
  test_track_cli.cpp
  test_track_math.cpp
  test_view_matching.cpp
  test_view_measures.cpp
  test_occluder_outline.cpp
  test_torso_view_cost.cpp
  test_torso_guide.cpp
  test_view_task.cpp
  test_head_camera_walk.cpp
  test_foot_localiser.cpp
  test_predicted_covariance.cpp
  test_screen_triangles.cpp
  test_visibility_cost.cpp
  test_visibility_engine.cpp
  test_visibility_map.cpp
  test_visibility_reference.cpp
  test_walk_sim.cpp
  test_tracker.cpp
)
target_link_libraries(sensable_tests PRIVATE sensable_engine sensable_planners sensable_perception_planning sensable_robots sensable_bench sensable_cli_options sensable_test_shaders sensable_warnings Catch2::Catch2
                      ${OpenCV_LIBS})
add_dependencies(sensable_tests sensable)  # the CLI tests run it
target_include_directories(sensable_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(sensable_tests PRIVATE SENSABLE_SCENES_DIR="${SENSABLE_SCENES_DIR}" SENSABLE_CLI="$<TARGET_FILE:sensable>"
                                                 SENSABLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Validation on for every test; results of one test never depend on another's cache.
set(SENSABLE_TEST_ENV "SENSABLE_VALIDATION=1;XDG_RUNTIME_DIR=/tmp")
catch_discover_tests(sensable_tests PROPERTIES ENVIRONMENT "${SENSABLE_TEST_ENV}")

# The command line: clear errors and non-zero exits on bad input, and a smoke run of
# the benchmark (tiny frames; timings are never asserted).
function(sensable_cli_test name exit expect)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:sensable>;${ARGN}" -DEXIT=${exit} "-DEXPECT=${expect}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
  set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "${SENSABLE_TEST_ENV}")
endfunction()
sensable_cli_test(devices zero "the device Sensable would use" devices)
sensable_cli_test(unknown_device nonzero "no Vulkan device matches 'no-such-gpu'" devices --device no-such-gpu)
sensable_cli_test(odd_i420 nonzero "even width and height" bench frontend --sizes 641x480 --frames 1)
sensable_cli_test(missing_frames nonzero "cannot be read" bench frontend --cube-dir /nonexistent --frames 1)
sensable_cli_test(sequence_unknown_trajectory nonzero "unknown trajectory 'orbit'" render-sequence
                  ${SENSABLE_SCENES_DIR}/stairs_white.json orbit -o ${CMAKE_CURRENT_BINARY_DIR}/never)
sensable_cli_test(sequence_missing_scene nonzero "nowhere.json: cannot be opened" render-sequence nowhere.json tripod
                  -o ${CMAKE_CURRENT_BINARY_DIR}/never)
sensable_cli_test(sequence_bad_distortion nonzero "expected 0, 4, 5 or 8 coefficients" render-sequence
                  ${SENSABLE_SCENES_DIR}/stairs_white.json tripod -o ${CMAKE_CURRENT_BINARY_DIR}/never --distortion 0.1,0.2)
sensable_cli_test(visibility_bench_smoke zero "max |error|" bench visibility --scenes cupboard.json:can --batches 1,4 --sizes 80x60
                  --runs 1 --checked 4 --json ${CMAKE_CURRENT_BINARY_DIR}/visibility_bench_smoke.json)
sensable_cli_test(perception_footsteps_smoke zero "perception_footsteps_plots/keep-in-view_costs.png" bench perception-footsteps
                  --scenarios ${PROJECT_SOURCE_DIR}/scenes/walk/keep_in_view.yaml --runs 1 --no-closed-loop
                  --json ${CMAKE_CURRENT_BINARY_DIR}/perception_footsteps_smoke.json
                  --plots ${CMAKE_CURRENT_BINARY_DIR}/perception_footsteps_plots)
# A target 10 m up: beyond the head's pitch from anywhere on the floor.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/high_target.json
     "{\"objects\": [{\"name\": \"box\", \"shape\": {\"type\": \"box\", \"size\": [0.4, 0.4, 0.4]},
       \"pose\": {\"translation\": [0, 0, 10]}}]}\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/unseen_target.yaml
     "robot: hrp2\nmap: {min: [-2, -2], max: [2, 2]}\nterrain: {scene: high_target.json}\nstart: [-1.5, 0, 0]\n"
     "goals: [[1.5, 0]]\nview: {target: box}\n")
sensable_cli_test(perception_footsteps_unseen zero "no plan: the target 'box' is out of view from all" bench perception-footsteps
                  --scenarios ${CMAKE_CURRENT_BINARY_DIR}/unseen_target.yaml --runs 1 --no-closed-loop
                  --json ${CMAKE_CURRENT_BINARY_DIR}/perception_footsteps_unseen.json)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/absent_target.yaml
     "robot: hrp2\nmap: {min: [-2, -2], max: [2, 2]}\nterrain: {scene: high_target.json}\nstart: [-1.5, 0, 0]\n"
     "goals: [[1.5, 0]]\nview: {target: cup}\n")
sensable_cli_test(perception_footsteps_absent nonzero "absent_target.yaml: view.target: 'cup' is not an object of" bench perception-footsteps
                  --scenarios ${CMAKE_CURRENT_BINARY_DIR}/absent_target.yaml --runs 1 --no-closed-loop)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/headless_robot.yaml "name: headless\nfoot: {length: 0.2, width: 0.1}\nactions: [[0.1, 0.2, 0]]\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/headless_view.yaml
     "robot: headless_robot.yaml\nmap: {min: [-2, -2], max: [2, 2]}\nterrain: {scene: high_target.json}\nstart: [-1.5, 0, 0]\n"
     "goals: [[1.5, 0]]\nview: {target: box}\n")
sensable_cli_test(perception_footsteps_headless nonzero "headless_robot.yaml: camera_height: is missing; perception-aware planning needs it"
                  bench perception-footsteps --scenarios ${CMAKE_CURRENT_BINARY_DIR}/headless_view.yaml --runs 1 --no-closed-loop)
sensable_cli_test(perception_footsteps_no_view nonzero "hrp2_stairs.yaml: view: is missing" bench perception-footsteps
                  --scenarios ${PROJECT_SOURCE_DIR}/scenes/walk/hrp2_stairs.yaml --runs 1)
sensable_cli_test(visibility_bench_no_target nonzero "cupboard.json: target: no object named 'sphere'" bench visibility
                  --scenes cupboard.json:sphere --runs 1)
sensable_cli_test(visibility_map_smoke zero "visibility_map_smoke.png (8 x 6 cells of 0.250 m)" visibility-map
                  ${SENSABLE_SCENES_DIR}/table_top.json --target cube --area -1,-0.5,1,1 --cell 0.25
                  -o ${CMAKE_CURRENT_BINARY_DIR}/visibility_map_smoke.png --grids ${CMAKE_CURRENT_BINARY_DIR}/visibility_map_smoke.csv)
sensable_cli_test(visibility_map_no_target nonzero "table_top.json: --target: no object named 'sphere' in the scene" visibility-map
                  ${SENSABLE_SCENES_DIR}/table_top.json --target sphere -o ${CMAKE_CURRENT_BINARY_DIR}/never.png)
sensable_cli_test(visibility_map_bad_grids nonzero "m.txt: --grids: expected a .npy or .csv file name" visibility-map
                  ${SENSABLE_SCENES_DIR}/table_top.json --target cube -o ${CMAKE_CURRENT_BINARY_DIR}/never.png --grids m.txt)
sensable_cli_test(access_bench_smoke zero "storage-buffer loads / texel fetches" bench access --count 1000 --frames 2
                  --json ${CMAKE_CURRENT_BINARY_DIR}/access_bench_smoke.json)
sensable_cli_test(render_bench_smoke zero "frames per second" bench render --width 64 --height 48 --frames 2
                  --json ${CMAKE_CURRENT_BINARY_DIR}/render_bench_smoke.json)
set(VISP_MBT /usr/share/visp-images-data/ViSP-images/mbt)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/behind.pos "0 0 -0.5 0 0 0\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/camera_800x600.yaml
     "%YAML:1.0\nimage_width: 800\nimage_height: 600\ncamera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n  data: [500, 0, 400, 0, 500, 300, 0, 0, 1]\n")
sensable_cli_test(track_cube zero "0 frames lost" track --model ${VISP_MBT}/cube.cao --init-pose ${VISP_MBT}/cube.0.pos
                  --camera ${VISP_MBT}/cube.xml --images ${VISP_MBT}/cube/image%04d.pgm)
sensable_cli_test(track_camera_size nonzero "is 800x600 but the frames are 640x480" track --model ${VISP_MBT}/cube.cao
                  --init-pose ${VISP_MBT}/cube.0.pos --camera ${CMAKE_CURRENT_BINARY_DIR}/camera_800x600.yaml
                  --images ${VISP_MBT}/cube/image%04d.pgm)
sensable_cli_test(track_behind nonzero "puts the model behind the camera" track --model ${VISP_MBT}/cube.cao
                  --init-pose ${CMAKE_CURRENT_BINARY_DIR}/behind.pos --camera ${VISP_MBT}/cube.xml --images ${VISP_MBT}/cube/image%04d.pgm)
# Automatic initialisation: the cube textured from frame 0, found again in frame 0, and
# tracked from a pose found in the sequence.
set(CUBE_VIEWS --views 16 --min-elevation -80 --max-elevation 80 --fill 0.3)
sensable_cli_test(photo_texture zero "6 triangles textured from the photo" photo-texture --model ${VISP_MBT}/cube.cao
                  --camera ${VISP_MBT}/cube.xml --image ${VISP_MBT}/cube/image0000.pgm --pose ${VISP_MBT}/cube.0.pos
                  -o ${CMAKE_CURRENT_BINARY_DIR}/cube_textured.gltf)
set_tests_properties(cli.photo_texture PROPERTIES FIXTURES_SETUP cube_texture)
sensable_cli_test(init_cube zero "regex:ViSP \\.pos: 0\\.02[0-9]* 0\\.10[0-9]* 0\\.50[0-9]*" init --model ${CMAKE_CURRENT_BINARY_DIR}/cube_textured.gltf
                  --camera ${VISP_MBT}/cube.xml --image ${VISP_MBT}/cube/image0000.pgm ${CUBE_VIEWS} --cache-dir off)
sensable_cli_test(init_untextured nonzero "could not initialise: the model has no texture" init --model ${VISP_MBT}/cube.cao
                  --camera ${VISP_MBT}/cube.xml --image ${VISP_MBT}/cube/image0000.pgm --views 2 --cache-dir off)
sensable_cli_test(track_init_auto zero "cube.cao resumed" track --model ${VISP_MBT}/cube.cao --init auto
                  --init-model ${CMAKE_CURRENT_BINARY_DIR}/cube_textured.gltf ${CUBE_VIEWS} --camera ${VISP_MBT}/cube.xml
                  --images ${VISP_MBT}/cube/image%04d.pgm)
# A suite sequence that finds the cube itself; its overlay (the only sequence is the
# worst) is drawn from an automatically initialised run too.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/cube_auto.yaml
     "sequences:\n  - name: cube-auto\n    images: ${VISP_MBT}/cube/image%04d.pgm\n    camera: ${VISP_MBT}/cube.xml\n"
     "    models: ${VISP_MBT}/cube.cao\n    init: auto\n"
     "    auto_init: {models: cube_textured.gltf, views: 16, min_elevation: -80, max_elevation: 80, fill: 0.3}\n")
sensable_cli_test(bench_run_init_auto zero "cube-auto initialises itself: cube found at frame 0 (view" bench run
                  ${CMAKE_CURRENT_BINARY_DIR}/cube_auto.yaml --frames 10 --baseline none -o ${CMAKE_CURRENT_BINARY_DIR}/bench_run_init_auto)
set_tests_properties(cli.init_cube cli.track_init_auto cli.bench_run_init_auto PROPERTIES FIXTURES_REQUIRED cube_texture)
sensable_cli_test(track_init_untextured zero "not found at the end; last attempt: could not initialise: the model has no texture"
                  track --model ${VISP_MBT}/cube.cao --init auto --camera ${VISP_MBT}/cube.xml
                  --images "${VISP_MBT}/cube/image000[0-4].pgm" --views 2)
sensable_cli_test(photo_texture_format nonzero "must end in .gltf" photo-texture --model ${VISP_MBT}/cube.cao
                  --camera ${VISP_MBT}/cube.xml --image ${VISP_MBT}/cube/image0000.pgm --pose ${VISP_MBT}/cube.0.pos
                  -o ${CMAKE_CURRENT_BINARY_DIR}/cube_textured.obj)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/times_backwards.txt "0.0\n0.033\n0.02\n")
sensable_cli_test(track_bad_timestamps nonzero "times_backwards.txt:3: timestamp: must increase" track --model ${VISP_MBT}/cube.cao
                  --init-pose ${VISP_MBT}/cube.0.pos --camera ${VISP_MBT}/cube.xml --images ${VISP_MBT}/cube/image%04d.pgm
                  --timestamps ${CMAKE_CURRENT_BINARY_DIR}/times_backwards.txt)
sensable_cli_test(track_config zero "0 frames lost" track --model ${VISP_MBT}/cube.cao --init-pose ${VISP_MBT}/cube.0.pos
                  --camera ${VISP_MBT}/cube.xml --images ${VISP_MBT}/cube/image%04d.pgm
                  --config ${PROJECT_SOURCE_DIR}/tools/tracker_defaults.yaml --node-spacing 8 --outer-iterations 1)
sensable_cli_test(track_no_frames nonzero "matches no file" track --model ${VISP_MBT}/cube.cao --init-pose ${VISP_MBT}/cube.0.pos
                  --camera ${VISP_MBT}/cube.xml --images "/nonexistent/*.pgm")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/nan.pos "0 0 nan 0 0 0\n")
sensable_cli_test(track_nan_pose nonzero "nan.pos: pose: holds a value that is not finite" track --model ${VISP_MBT}/cube.cao
                  --init-pose ${CMAKE_CURRENT_BINARY_DIR}/nan.pos --camera ${VISP_MBT}/cube.xml --images ${VISP_MBT}/cube/image%04d.pgm)
# Two good frames, then one cut off after its header.
if(EXISTS ${VISP_MBT}/cube/image0001.pgm)
  set(TRUNCATED ${CMAKE_CURRENT_BINARY_DIR}/truncated_sequence)
  file(COPY ${VISP_MBT}/cube/image0000.pgm ${VISP_MBT}/cube/image0001.pgm DESTINATION ${TRUNCATED})
  file(WRITE ${TRUNCATED}/image0002.pgm "P5\n640 480\n255\nonly a few bytes")
  sensable_cli_test(track_truncated_frame nonzero "image0002.pgm: frame: cannot be read as an image" track --model
                    ${VISP_MBT}/cube.cao --init-pose ${VISP_MBT}/cube.0.pos --camera ${VISP_MBT}/cube.xml
                    --images ${TRUNCATED}/image%04d.pgm --poses-out ${TRUNCATED}/poses.txt)
endif()
sensable_cli_test(track_bench_smoke zero "median ms per frame" bench track --sizes 160x120 --frames 5
                  --json ${CMAKE_CURRENT_BINARY_DIR}/track_bench_smoke.json)
sensable_cli_test(bench_smoke zero "ratio GPU wall / OpenCV" bench frontend --sizes 64x48 --frames 2
                  --json ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.json)
# The cube twice, five frames each, in two child processes; then a suite mistake.
set(CUBE_SEQUENCE "    images: ${VISP_MBT}/cube/image%04d.pgm\n    camera: ${VISP_MBT}/cube.xml\n    models: ${VISP_MBT}/cube.cao\n    init: ${VISP_MBT}/cube.0.pos\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/two_cubes.yaml
     "suite: two-cubes\nsequences:\n  - name: cube-a\n${CUBE_SEQUENCE}  - name: cube-b\n${CUBE_SEQUENCE}")
sensable_cli_test(bench_run_jobs zero "| cube-b | 5 |" bench run ${CMAKE_CURRENT_BINARY_DIR}/two_cubes.yaml --jobs 2 --frames 5
                  -o ${CMAKE_CURRENT_BINARY_DIR}/bench_run_jobs)
sensable_cli_test(bench_run_only nonzero "has no sequence named 'cube-c'" bench run ${CMAKE_CURRENT_BINARY_DIR}/two_cubes.yaml
                  --only cube-c -o ${CMAKE_CURRENT_BINARY_DIR}/never)
# The check above matches whole phrases: "0 frames lost" is not found in "10 frames lost".
add_test(NAME cli.expect_whole_phrase
         COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${CMAKE_COMMAND};-E;echo;tracked, 10 frames lost" -DEXIT=zero "-DEXPECT=0 frames lost"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
set_tests_properties(cli.expect_whole_phrase PROPERTIES WILL_FAIL TRUE)
