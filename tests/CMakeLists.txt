find_package(GTest REQUIRED)
include(GoogleTest)

set(LASERGRASP_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Third-party data for tests (tests that need it skip when it is absent)")

# Tests never see the template libraries a developer captured: XDG_DATA_HOME points at an empty
# folder of the build tree (Pipeline loads libraries from pose.library_dir, else from there).
set(LASERGRASP_TEST_ENVIRONMENT "XDG_DATA_HOME=${CMAKE_CURRENT_BINARY_DIR}/no-user-data")

# One test executable per stage folder of tests/unit, so a stage builds and runs on its own.
function(lasergrasp_unit_tests stage)
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${stage}/*.cpp)
    if(NOT sources)
        return()
    endif()
    set(target unit_${stage})
    add_executable(${target} ${sources})
    target_link_libraries(${target} PRIVATE lasergrasp::core_all lasergrasp_test_support
                          GTest::gtest GTest::gtest_main ${ARGN})
    target_compile_definitions(${target} PRIVATE
        LASERGRASP_SHARED_DATA="${LASERGRASP_SHARED_DATA}"
        LASERGRASP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    lasergrasp_warnings(${target})
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
        PROPERTIES LABELS unit ENVIRONMENT "${LASERGRASP_TEST_ENVIRONMENT}")
endfunction()

file(GLOB SUPPORT_SOURCES CONFIGURE_DEPENDS support/*.cpp)
add_library(lasergrasp_test_support STATIC ${SUPPORT_SOURCES})
target_include_directories(lasergrasp_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lasergrasp_test_support PUBLIC lasergrasp::core_all opencv_imgcodecs GTest::gtest
                      ${PCL_IO_LIBRARIES})  # PoseFixtures reads milk.pcd
target_compile_definitions(lasergrasp_test_support PRIVATE
    LASERGRASP_SHARED_DATA="${LASERGRASP_SHARED_DATA}" LASERGRASP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
lasergrasp_warnings(lasergrasp_test_support)

lasergrasp_unit_tests(common)
lasergrasp_unit_tests(params)
lasergrasp_unit_tests(sensor)
lasergrasp_unit_tests(io lasergrasp_ros opencv_videoio)  # writes bags and videos of real frames
lasergrasp_unit_tests(runtime)
lasergrasp_unit_tests(eval ${PCL_IO_LIBRARIES})  # mOSD scenes are PCD files
lasergrasp_unit_tests(sim)
lasergrasp_unit_tests(cloud ${PCL_IO_LIBRARIES})  # the Kinect-frame check reads a PCD
lasergrasp_unit_tests(vision ${PCL_IO_LIBRARIES})  # the CNN test reads a real Kinect scene (PCD)
lasergrasp_unit_tests(pose ${PCL_IO_LIBRARIES})  # registration is tested on PCL's milk.pcd
lasergrasp_unit_tests(arm)
lasergrasp_unit_tests(grasp)
lasergrasp_unit_tests(app lasergrasp_app_common)  # the executables' process settings

if(LASERGRASP_BUILD_GUI)
    add_subdirectory(gui)
endif()

# The layers of docs/architecture.md: no folder includes a folder above it (a stage no sim/, the
# GUI no eval/ or sim/ header); the link closure is checked when CMake configures.
add_test(NAME architecture_layers
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/CheckLayers.cmake)
set_tests_properties(architecture_layers PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "files follow the rules")

# The headless tool end to end: version, a short run with a JSON report, and bad input.
add_test(NAME cli_version COMMAND lasergrasp-cli --version)
set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "lasergrasp-cli [0-9]+\\.[0-9]+")
add_test(NAME cli_run_demo COMMAND lasergrasp-cli run --scene demo --frames 10 --json -)
set_tests_properties(cli_run_demo PROPERTIES
    PASS_REGULAR_EXPRESSION "\"ms_per_frame_p50\".*\"ms_per_frame_p95\"" LABELS cli)
add_test(NAME cli_run_missing_scene_falls_back
         COMMAND lasergrasp-cli run --scene /nonexistent/scene.json --frames 3 --json -)
set_tests_properties(cli_run_missing_scene_falls_back PROPERTIES
    PASS_REGULAR_EXPRESSION "/nonexistent/scene.json.*using the demo scene" LABELS cli)
add_test(NAME cli_bad_params_file_is_an_error
         COMMAND lasergrasp-cli run --params /nonexistent/params.json --frames 3)
set_tests_properties(cli_bad_params_file_is_an_error PROPERTIES
    PASS_REGULAR_EXPRESSION "error: /nonexistent/params.json: cannot open the file" LABELS cli)
# A library that does not load is said, and the run goes on without it.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/params-bad-library-dir.json
     "{\"schema\": 1, \"parameters\": {\"pose.library_dir\": "
     "\"${CMAKE_CURRENT_SOURCE_DIR}/data/library-dir-with-a-bad-library\"}}")
add_test(NAME cli_run_says_which_library_was_left_out
         COMMAND lasergrasp-cli run --frames 3
                 --params ${CMAKE_CURRENT_BINARY_DIR}/params-bad-library-dir.json)
set_tests_properties(cli_run_says_which_library_was_left_out PROPERTIES
    PASS_REGULAR_EXPRESSION "warning: template library left out: .*broken/metadata.json.*frames processed"
    LABELS cli)
add_test(NAME cli_missing_laser_weights_is_an_error
         COMMAND lasergrasp-cli run --frames 3
                 --params ${CMAKE_CURRENT_SOURCE_DIR}/data/params-missing-laser-weights.json)
set_tests_properties(cli_missing_laser_weights_is_an_error PROPERTIES
    PASS_REGULAR_EXPRESSION "/nonexistent/laser-weights.json: cannot open" LABELS cli)
add_test(NAME cli_snapshot_for_detect_laser
         COMMAND lasergrasp-cli snapshot --frame 5 --prefix ${CMAKE_CURRENT_BINARY_DIR}/cli-snap-)
set_tests_properties(cli_snapshot_for_detect_laser PROPERTIES
    FIXTURES_SETUP cli_snapshot LABELS cli)
add_test(NAME cli_detect_laser_on_a_simulated_frame
         COMMAND lasergrasp-cli detect-laser --image ${CMAKE_CURRENT_BINARY_DIR}/cli-snap-color.png)
set_tests_properties(cli_detect_laser_on_a_simulated_frame PROPERTIES FIXTURES_REQUIRED cli_snapshot
    PASS_REGULAR_EXPRESSION "\"status\": \"laser at \\(29[0-9]\\.[0-9], 22[0-9]\\.[0-9]\\)" LABELS cli)
add_test(NAME cli_eval_laser_photos_bad_labels
         COMMAND lasergrasp-cli eval-laser-photos --labels /nonexistent/labels.csv)
set_tests_properties(cli_eval_laser_photos_bad_labels PROPERTIES
    PASS_REGULAR_EXPRESSION "error: /nonexistent/labels.csv: cannot read the photo labels" LABELS cli)
add_test(NAME cli_fit_laser_weights_needs_out COMMAND lasergrasp-cli fit-laser-weights --frames 5)
set_tests_properties(cli_fit_laser_weights_needs_out PROPERTIES
    PASS_REGULAR_EXPRESSION "--out is required" LABELS cli)
add_test(NAME cli_eval_segmentation_sim COMMAND lasergrasp-cli eval-segmentation --sim 1 --seed 2)
set_tests_properties(cli_eval_segmentation_sim PROPERTIES
    PASS_REGULAR_EXPRESSION "\"determination\".*\"mean_iou\"" LABELS cli)
add_test(NAME cli_eval_segmentation_needs_a_source COMMAND lasergrasp-cli eval-segmentation)
set_tests_properties(cli_eval_segmentation_needs_a_source PROPERTIES
    PASS_REGULAR_EXPRESSION "give --mosd or --sim" LABELS cli)
add_test(NAME cli_detect_laser_not_an_image
         COMMAND lasergrasp-cli detect-laser --image ${CMAKE_SOURCE_DIR}/CMakeLists.txt)
set_tests_properties(cli_detect_laser_not_an_image PROPERTIES
    PASS_REGULAR_EXPRESSION "CMakeLists.txt: not a readable image" LABELS cli)

# Pose: a small bench (one object, one repeat) and a capture written to the build tree.
add_test(NAME cli_bench_pose_small
         COMMAND lasergrasp-cli bench-pose --objects banana --repeats 1 --methods vfh,vfh+model-icp
                 --json -)
set_tests_properties(cli_bench_pose_small PROPERTIES
    PASS_REGULAR_EXPRESSION "\"default\": \"vfh\\+model-icp\".*\"E_r\"" LABELS cli)
add_test(NAME cli_bench_pose_unknown_object
         COMMAND lasergrasp-cli bench-pose --objects banana,knife)
set_tests_properties(cli_bench_pose_unknown_object PROPERTIES
    PASS_REGULAR_EXPRESSION "object 'knife' is unknown" LABELS cli)
add_test(NAME cli_eval_lock_needs_a_folder
         COMMAND lasergrasp-cli eval-lock --mosd /nonexistent/mosd)
set_tests_properties(cli_eval_lock_needs_a_folder PROPERTIES
    PASS_REGULAR_EXPRESSION "--mosd: Directory does not exist: /nonexistent/mosd" LABELS cli)
add_test(NAME cli_bench_pose_camera_jitter_needs_two_numbers
         COMMAND lasergrasp-cli bench-pose --objects banana --camera-jitter 10)
set_tests_properties(cli_bench_pose_camera_jitter_needs_two_numbers PROPERTIES
    PASS_REGULAR_EXPRESSION "camera-jitter: At least 2 required" LABELS cli)
add_test(NAME cli_capture_templates
         COMMAND lasergrasp-cli capture-templates --object spoon --templates 3
                 --out ${CMAKE_CURRENT_BINARY_DIR}/cli-library-spoon)
set_tests_properties(cli_capture_templates PROPERTIES
    PASS_REGULAR_EXPRESSION "cli-library-spoon: 3 views of spoon" LABELS cli)
add_test(NAME cli_json_to_a_full_disk_fails COMMAND lasergrasp-cli bench-arm --poses 2 --json /dev/full)
set_tests_properties(cli_json_to_a_full_disk_fails PROPERTIES LABELS cli
                     PASS_REGULAR_EXPRESSION "/dev/full: cannot write the file")
# Two good-looking images of different sizes: the source stops on the second. The run processed a
# frame, but lost the rest: exit 1.
add_test(NAME cli_run_fails_when_the_source_stops_on_an_error
         COMMAND lasergrasp-cli run --frames 5 --json /dev/null
                 --source images:${CMAKE_CURRENT_SOURCE_DIR}/corpus/recording/images-different-sizes)
set_tests_properties(cli_run_fails_when_the_source_stops_on_an_error PROPERTIES LABELS cli
                     WILL_FAIL TRUE)
add_test(NAME cli_find_model_missing_file
         COMMAND lasergrasp-cli find-model --model /nonexistent/milk.pcd --scene /nonexistent/s.pcd)
set_tests_properties(cli_find_model_missing_file PROPERTIES
    PASS_REGULAR_EXPRESSION "error: /nonexistent/milk.pcd: file not found" LABELS cli)
add_test(NAME cli_bench_arm COMMAND lasergrasp-cli bench-arm --poses 50)
set_tests_properties(cli_bench_arm PROPERTIES
    PASS_REGULAR_EXPRESSION "\"ik_us_p50\".*\"reached\": 1\\.0" LABELS cli)
# Grasp: one trial of one object, laser to lift, and a bad object name.
add_test(NAME cli_grasp_trials_small
         COMMAND lasergrasp-cli grasp-trials --trials 1 --objects ball --json -)
set_tests_properties(cli_grasp_trials_small PROPERTIES
    PASS_REGULAR_EXPRESSION
    "\"ball\": {.*\"laser_detections\": 1,.*\"redraws\": [0-9]+,.*\"successes\": 1,.*\"trials\": 1.*\"teaching\": {.*\"centroid\": {.*\"judged\": {"
    LABELS cli)
add_test(NAME cli_grasp_trials_unknown_object
         COMMAND lasergrasp-cli grasp-trials --trials 1 --objects ball,knife)
set_tests_properties(cli_grasp_trials_unknown_object PROPERTIES
    PASS_REGULAR_EXPRESSION "object 'knife' is unknown" LABELS cli)

# Sources: record a simulated session, replay it through tum:, real data through pcd:, and
# the messages of bad sources.
set(cli_recording ${CMAKE_CURRENT_BINARY_DIR}/cli-recording)
add_test(NAME cli_record_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${cli_recording})
set_tests_properties(cli_record_clean PROPERTIES FIXTURES_SETUP cli_record_clean LABELS cli)
add_test(NAME cli_record_sim
         COMMAND lasergrasp-cli record --frames 15 --out ${cli_recording} --json -)
set_tests_properties(cli_record_sim PROPERTIES FIXTURES_REQUIRED cli_record_clean
    FIXTURES_SETUP cli_recording LABELS cli
    PASS_REGULAR_EXPRESSION "\"dropped\": 0,.*\"frames\": 15,")
add_test(NAME cli_run_recorded_tum
         COMMAND lasergrasp-cli run --source tum:${cli_recording} --frames 10 --json -)
set_tests_properties(cli_run_recorded_tum PROPERTIES FIXTURES_REQUIRED cli_recording LABELS cli
    PASS_REGULAR_EXPRESSION "\"dropped\": 0,.*\"frames\": 10,.*\"stages_ms\": {.*\"laser\"")
add_test(NAME cli_eval_footage
         COMMAND lasergrasp-cli eval-detection --source tum:${cli_recording}
                 --labels ${CMAKE_CURRENT_SOURCE_DIR}/data/cli-footage-labels.csv)
set_tests_properties(cli_eval_footage PROPERTIES FIXTURES_REQUIRED cli_recording LABELS cli
    PASS_REGULAR_EXPRESSION "\"fp_rate\".*\"frames\": 15,.*\"labelled\": 3,.*\"laser_recall\".*\"px_error_p50\"")
add_test(NAME cli_detect_laser_on_a_source
         COMMAND lasergrasp-cli detect-laser --source tum:${cli_recording})
set_tests_properties(cli_detect_laser_on_a_source PROPERTIES FIXTURES_REQUIRED cli_recording
    LABELS cli PASS_REGULAR_EXPRESSION "{\"frame\":14,.*\"status\":")
if(EXISTS ${LASERGRASP_SHARED_DATA}/mosd/learn)
    add_test(NAME cli_run_real_mosd
             COMMAND lasergrasp-cli run --source pcd:${LASERGRASP_SHARED_DATA}/mosd/learn
                     --frames 10 --json -)
    set_tests_properties(cli_run_real_mosd PROPERTIES LABELS cli
        PASS_REGULAR_EXPRESSION "\"errors\": 0,.*\"frames\": 10,.*\"segmentation\"")
endif()
add_test(NAME cli_devices COMMAND lasergrasp-cli devices)
set_tests_properties(cli_devices PROPERTIES PASS_REGULAR_EXPRESSION "\"openni2\": \\[" LABELS cli)
add_test(NAME cli_missing_video_is_an_error
         COMMAND lasergrasp-cli run --source video:/nonexistent/clip.avi)
set_tests_properties(cli_missing_video_is_an_error PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "error: /nonexistent/clip.avi: no such video file")
add_test(NAME cli_unknown_source_is_an_error COMMAND lasergrasp-cli run --source /data/clip.avi)
set_tests_properties(cli_unknown_source_is_an_error PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "not a source; give one of images: openni2: pcd: rosbag: sim:")
add_test(NAME cli_eval_footage_needs_an_ending_source
         COMMAND lasergrasp-cli eval-detection --source sim:demo
                 --labels ${CMAKE_CURRENT_SOURCE_DIR}/data/cli-footage-labels.csv)
set_tests_properties(cli_eval_footage_needs_an_ending_source PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "never ends: give a recording")

get_property(cli_tests DIRECTORY PROPERTY TESTS)
set_property(TEST ${cli_tests} APPEND PROPERTY ENVIRONMENT "${LASERGRASP_TEST_ENVIRONMENT}")

# Bad inputs, tests/corpus/<loader>/: each through the CLI, parameters and scenes through the GUI
# too, must end by itself within 10 s with a message naming the file (corpus/RunCase.cmake).
function(lasergrasp_corpus_case name input)  # ARGN: the command line
    string(REPLACE ";" "|" command "${ARGN}")
    add_test(NAME corpus_${name}
             COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${command}" -DNAME=${input}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/corpus/RunCase.cmake)
    set_tests_properties(corpus_${name} PROPERTIES LABELS corpus TIMEOUT 30
                         ENVIRONMENT "${LASERGRASP_TEST_ENVIRONMENT}")
endfunction()
set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(cli $<TARGET_FILE:lasergrasp-cli>)
set(gui $<TARGET_FILE:lasergrasp>)
foreach(kind params scene)
    file(GLOB inputs CONFIGURE_DEPENDS ${corpus}/${kind}/*)
    # A FIFO, which git cannot hold: opening it for reading would wait for a writer.
    set(fifo ${CMAKE_CURRENT_BINARY_DIR}/corpus-${kind}-made/a-fifo.json)
    file(REMOVE_RECURSE ${CMAKE_CURRENT_BINARY_DIR}/corpus-${kind}-made)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus-${kind}-made)
    execute_process(COMMAND mkfifo ${fifo})
    foreach(input ${inputs} ${fifo})
        get_filename_component(name ${input} NAME)
        lasergrasp_corpus_case(${kind}_${name}_cli ${name} ${cli} run --frames 2 --${kind} ${input})
        # The screenshot's name must not hold the input's: the GUI prints it.
        string(MD5 shot ${name})
        lasergrasp_corpus_case(${kind}_${name}_gui ${name} ${gui} --${kind} ${input} --frames 1
                               --screenshot ${CMAKE_CURRENT_BINARY_DIR}/corpus-${shot}.png)
    endforeach()
endforeach()
file(GLOB inputs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${corpus}/pcd/*.pcd)
foreach(input ${inputs})
    get_filename_component(name ${input} NAME)
    lasergrasp_corpus_case(pcd_${name}_model ${name} ${cli} find-model --model ${input}
                           --scene ${input})
    lasergrasp_corpus_case(pcd_${name}_scene ${name} ${cli} find-model
                           --model ${corpus}/pcd/valid-model/model.pcd --scene ${input})
endforeach()
# A mesh goes in through a scene that places it; the scene is written at configure time.
file(GLOB inputs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${corpus}/mesh/*)
foreach(input ${inputs})
    get_filename_component(name ${input} NAME)
    # Named by a hash: a message naming the scene or the screenshot must not pass for the mesh.
    string(MD5 hash ${name})
    set(scene ${CMAKE_CURRENT_BINARY_DIR}/corpus-mesh-${hash}.json)
    file(WRITE ${scene} "{\"schema\": 1, \"objects\": [{\"class\": \"cup\", \"mesh\": \"${input}\", \"position\": [0, 0, 0]}]}\n")
    lasergrasp_corpus_case(mesh_${name}_cli ${name} ${cli} run --frames 2 --scene ${scene})
    lasergrasp_corpus_case(mesh_${name}_gui ${name} ${gui} --scene ${scene} --frames 1
                           --screenshot ${CMAKE_CURRENT_BINARY_DIR}/corpus-${hash}.png)
endforeach()
file(GLOB inputs CONFIGURE_DEPENDS ${corpus}/labels/*.csv)
foreach(input ${inputs})
    get_filename_component(name ${input} NAME)
    lasergrasp_corpus_case(labels_${name} ${name} ${cli} eval-laser-photos --labels ${input})
endforeach()
# Detector model descriptions: the CNN variant of eval-detection loads the file.
file(GLOB inputs CONFIGURE_DEPENDS ${corpus}/model-config/*.json)
foreach(input ${inputs})
    get_filename_component(name ${input} NAME)
    lasergrasp_corpus_case(model-config_${name} ${name} ${cli} eval-detection --frames 1
                           --model ${input})
endforeach()
# Template libraries, each a folder of corpus/library (or, for what git cannot hold, one made
# here). pose.library_dir names a folder of its own holding only that library (by a link), named
# by a hash so that a message naming the folder does not pass for one naming the library; a file
# of corpus/library is itself given as pose.library_dir. Each runs through `run` and the GUI
# (Pipeline loads pose.library_dir) and through bench-pose --library (loadTemplateLibrary).
set(made ${CMAKE_CURRENT_BINARY_DIR}/corpus-library-made)
file(REMOVE_RECURSE ${made})
string(REPEAT "[" 80000 open)
string(REPEAT "]" 80000 close)
file(WRITE ${made}/metadata-deep-nesting/metadata.json "{\"schema\": 1, \"name\": ${open}${close}}")
file(MAKE_DIRECTORY ${made}/metadata-a-fifo ${made}/metadata-huge-file)
execute_process(COMMAND mkfifo ${made}/metadata-a-fifo/metadata.json)
# Sparse: 2 GiB that take no disk.
execute_process(COMMAND truncate -s 2G ${made}/metadata-huge-file/metadata.json)
file(CREATE_LINK symlink-loop ${made}/symlink-loop SYMBOLIC)
file(GLOB inputs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${corpus}/library/*)
foreach(input ${inputs} ${made}/metadata-deep-nesting ${made}/metadata-a-fifo
        ${made}/metadata-huge-file ${made}/symlink-loop)
    get_filename_component(name ${input} NAME)
    string(MD5 hash ${name})
    set(dir ${CMAKE_CURRENT_BINARY_DIR}/corpus-library-${hash})
    if(IS_DIRECTORY ${input} OR IS_SYMLINK ${input})
        file(REMOVE_RECURSE ${dir})
        file(MAKE_DIRECTORY ${dir})
        file(CREATE_LINK ${input} ${dir}/${name} SYMBOLIC)
        set(library ${dir}/${name})
    else()
        set(dir ${input})
        set(library ${input})
    endif()
    set(params ${CMAKE_CURRENT_BINARY_DIR}/corpus-library-${hash}.json)
    file(WRITE ${params} "{\"schema\": 1, \"parameters\": {\"pose.library_dir\": \"${dir}\"}}\n")
    lasergrasp_corpus_case(library_${name}_cli ${name} ${cli} run --frames 2 --params ${params})
    lasergrasp_corpus_case(library_${name}_bench ${name} ${cli} bench-pose --objects cup
                           --repeats 1 --library ${library})
    lasergrasp_corpus_case(library_${name}_gui ${name} ${gui} --params ${params} --frames 1
                           --screenshot ${CMAKE_CURRENT_BINARY_DIR}/corpus-${hash}.png)
endforeach()
# Recordings, corpus/recording/SCHEME-CASE: a file or folder given as --source SCHEME:PATH, and
# what git cannot hold made here (a FIFO, a path that does not exist).
set(made ${CMAKE_CURRENT_BINARY_DIR}/corpus-recording-made)
file(REMOVE_RECURSE ${made})
file(COPY ${corpus}/recording/tum-depth-wrong-size/ DESTINATION ${made}/tum-rgb-txt-a-fifo)
file(REMOVE ${made}/tum-rgb-txt-a-fifo/rgb.txt)
execute_process(COMMAND mkfifo ${made}/tum-rgb-txt-a-fifo/rgb.txt ${made}/video-a-fifo.avi)
file(GLOB inputs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${corpus}/recording/*)
foreach(input ${inputs} ${made}/tum-rgb-txt-a-fifo ${made}/video-a-fifo.avi
        ${made}/images-no-such-folder)
    get_filename_component(name ${input} NAME)
    string(REGEX REPLACE "-.*" "" scheme ${name})
    string(MD5 hash ${name})
    # The report to /dev/null: it names the source whatever happened.
    lasergrasp_corpus_case(recording_${name}_cli ${name} ${cli} run --frames 2 --json /dev/null
                           --source ${scheme}:${input})
    lasergrasp_corpus_case(recording_${name}_gui ${name} ${gui} --source ${scheme}:${input}
                           --frames 2 --screenshot ${CMAKE_CURRENT_BINARY_DIR}/corpus-${hash}.png)
endforeach()
