# lasergrasp::core: the whole pipeline, no Qt Widgets, no GUI rendering. One static library per
# folder, in layers (docs/architecture.md, "Layers"):
#
#   eval      benchmarks, trials, headless runs: linked by lasergrasp-cli and the tests only
#   sim       the simulated world and its adapters (turntable, arm set-up, grasp world): a leaf
#   runtime   Pipeline, Worker, FrameProcessor, FrameResult, GraspStage: wires the stages
#   stages    sensor, io, cloud, vision, pose, arm, grasp: know nothing of the simulation
#   common    common/ and params/: value types, paths, meshes, the parameter table
#
# A library links only the layers below it. tests/architecture/CheckLayers.cmake keeps the
# includes so, and lasergrasp_check_link_closure (below) the links.

# lasergrasp_core_library(NAME FOLDERS f... PUBLIC libs... PRIVATE libs...): a library of the
# sources of its folders, with the project's warnings.
function(lasergrasp_core_library name)
    cmake_parse_arguments(ARG "" "" "FOLDERS;PUBLIC;PRIVATE" ${ARGN})
    set(sources)
    foreach(folder IN LISTS ARG_FOLDERS)
        file(GLOB folder_sources CONFIGURE_DEPENDS ${folder}/*.cpp)
        list(APPEND sources ${folder_sources})
    endforeach()
    add_library(lasergrasp_core_${name} STATIC ${sources})
    target_link_libraries(lasergrasp_core_${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
    lasergrasp_warnings(lasergrasp_core_${name})
endfunction()

lasergrasp_core_library(common FOLDERS common params
    PUBLIC Eigen3::Eigen opencv_core Threads::Threads
    PRIVATE nlohmann_json::nlohmann_json assimp::assimp)
target_include_directories(lasergrasp_core_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_BINARY_DIR}/generated)
target_include_directories(lasergrasp_core_common SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
# EIGEN_HAS_CXX17_OVERALIGN=0: Debian builds PCL as C++14, where Eigen's aligned types (PCL's
# clouds, models, searches) get class-specific operator new/delete (malloc/free). In this C++17
# code they would get none, so the same inline class would delete with the global operator
# delete an object PCL allocated with malloc (a virtual destructor of our copy of the vtable
# interposes PCL's): one definition of each class, as PCL's, is kept by building with 0.
target_compile_definitions(lasergrasp_core_common PUBLIC ${PCL_DEFINITIONS} EIGEN_HAS_CXX17_OVERALIGN=0
                           PRIVATE LASERGRASP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The stages.
lasergrasp_core_library(sensor FOLDERS sensor
    PUBLIC lasergrasp_core_common opencv_imgproc)
# Cameras and recordings behind FrameSource (video, images, TUM, PCD, ROS bags, OpenNI2).
set(lasergrasp_io_folders io)
if(LASERGRASP_WITH_ROS)
    list(APPEND lasergrasp_io_folders io/ros)
endif()
lasergrasp_core_library(io FOLDERS ${lasergrasp_io_folders}
    PUBLIC lasergrasp_core_sensor
    PRIVATE opencv_imgcodecs opencv_videoio nlohmann_json::nlohmann_json PkgConfig::OpenNI2
            lasergrasp_ros ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES})
lasergrasp_core_library(cloud FOLDERS cloud
    PUBLIC lasergrasp_core_sensor
    PRIVATE ${PCL_COMMON_LIBRARIES} ${PCL_FILTERS_LIBRARIES} ${PCL_SEGMENTATION_LIBRARIES}
            ${PCL_SEARCH_LIBRARIES} ${PCL_KDTREE_LIBRARIES} ${PCL_SAMPLE_CONSENSUS_LIBRARIES})
lasergrasp_core_library(vision FOLDERS vision
    PUBLIC lasergrasp_core_sensor
    PRIVATE opencv_dnn opencv_imgcodecs opencv_ml nlohmann_json::nlohmann_json)
# Pose estimation (template matching, registration): the heaviest PCL templates.
lasergrasp_core_library(pose FOLDERS pose
    PUBLIC lasergrasp_core_cloud lasergrasp_core_io
    PRIVATE nlohmann_json::nlohmann_json ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES}
            ${PCL_FILTERS_LIBRARIES} ${PCL_FEATURES_LIBRARIES} ${PCL_REGISTRATION_LIBRARIES}
            ${PCL_KDTREE_LIBRARIES} ${PCL_SEARCH_LIBRARIES} ${PCL_KEYPOINTS_LIBRARIES}
            ${PCL_RECOGNITION_LIBRARIES} FLANN::FLANN)  # FLANN: PCL finds it (batched search)
# Arm model (Kinova Jaco kinematics through orocos KDL, collisions through FCL and octomap,
# both kept out of the public headers).
lasergrasp_core_library(arm FOLDERS arm
    PUBLIC lasergrasp_core_common
    PRIVATE ${orocos_kdl_LIBRARIES} nlohmann_json::nlohmann_json fcl)
target_include_directories(lasergrasp_core_arm SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
lasergrasp_core_library(grasp FOLDERS grasp
    PUBLIC lasergrasp_core_arm)

# The runtime above the stages.
lasergrasp_core_library(runtime FOLDERS runtime
    PUBLIC lasergrasp_core_sensor lasergrasp_core_cloud lasergrasp_core_vision
           lasergrasp_core_pose lasergrasp_core_arm lasergrasp_core_grasp
    PRIVATE ${PCL_COMMON_LIBRARIES} nlohmann_json::nlohmann_json)

# The simulation: a leaf over the stages' value types.
lasergrasp_core_library(sim FOLDERS sim
    PUBLIC lasergrasp_core_sensor lasergrasp_core_pose lasergrasp_core_grasp
    PRIVATE nlohmann_json::nlohmann_json opencv_imgcodecs ${PCL_KDTREE_LIBRARIES})

# The evaluations: every stage, the runtime and the simulation together.
lasergrasp_core_library(eval FOLDERS eval
    PUBLIC lasergrasp_core_runtime lasergrasp_core_sim
    PRIVATE nlohmann_json::nlohmann_json opencv_imgcodecs opencv_ml ${PCL_COMMON_LIBRARIES}
            ${PCL_IO_LIBRARIES} ${PCL_KDTREE_LIBRARIES})

# What a product (the GUI) links: the runtime and the simulation, never the evaluations.
add_library(lasergrasp_core INTERFACE)
target_link_libraries(lasergrasp_core INTERFACE lasergrasp_core_runtime lasergrasp_core_sim)
add_library(lasergrasp::core ALIAS lasergrasp_core)
# What the CLI and the tests link: everything.
add_library(lasergrasp_core_all INTERFACE)
target_link_libraries(lasergrasp_core_all INTERFACE lasergrasp_core lasergrasp_core_eval)
add_library(lasergrasp::core_all ALIAS lasergrasp_core_all)
