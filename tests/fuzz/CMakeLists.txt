# libFuzzer targets, one per loader (LASERGRASP_FUZZ, the fuzz preset; run by tools/fuzz.sh).
# Each links the same public function the app uses, and the fuzzer's own main.

add_library(lasergrasp_fuzz_support STATIC FuzzSupport.cpp)
target_include_directories(lasergrasp_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
lasergrasp_warnings(lasergrasp_fuzz_support)

# lasergrasp_fuzz_target(NAME SOURCE libs...): an executable fuzz_NAME.
function(lasergrasp_fuzz_target name source)
    add_executable(fuzz_${name} ${source})
    target_link_libraries(fuzz_${name} PRIVATE lasergrasp_fuzz_support ${ARGN})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    lasergrasp_warnings(fuzz_${name})
endfunction()

lasergrasp_fuzz_target(scene_json FuzzSceneJson.cpp lasergrasp_core_sim)
lasergrasp_fuzz_target(parameter_json FuzzParameterJson.cpp lasergrasp_core_common)
lasergrasp_fuzz_target(pcd FuzzPcd.cpp lasergrasp_core_io ${PCL_COMMON_LIBRARIES})
lasergrasp_fuzz_target(library_metadata FuzzLibraryMetadata.cpp lasergrasp_core_pose)
lasergrasp_fuzz_target(laser_photo_labels FuzzLaserPhotoLabels.cpp lasergrasp_core_eval)
lasergrasp_fuzz_target(cnn_config FuzzCnnConfig.cpp lasergrasp_core_vision)
