# lasergrasp::core: the whole pipeline, no Qt Widgets, no GUI rendering.
# Split in two libraries so that the simulation can change without rebuilding the rest.

file(GLOB CORE_BASE_SOURCES CONFIGURE_DEPENDS
     common/*.cpp params/*.cpp sensor/*.cpp cloud/*.cpp)
list(APPEND CORE_BASE_SOURCES pipeline/Worker.cpp pipeline/HeadlessRun.cpp)
add_library(lasergrasp_core_base STATIC ${CORE_BASE_SOURCES})
target_include_directories(lasergrasp_core_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_BINARY_DIR}/generated)
target_include_directories(lasergrasp_core_base SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_compile_definitions(lasergrasp_core_base PUBLIC ${PCL_DEFINITIONS}
                           PRIVATE LASERGRASP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(lasergrasp_core_base
    PUBLIC Eigen3::Eigen opencv_core opencv_imgproc Threads::Threads
    PRIVATE nlohmann_json::nlohmann_json ${PCL_COMMON_LIBRARIES} ${PCL_FILTERS_LIBRARIES}
            ${PCL_SEGMENTATION_LIBRARIES} ${PCL_SEARCH_LIBRARIES} ${PCL_KDTREE_LIBRARIES}
            ${PCL_SAMPLE_CONSENSUS_LIBRARIES})
lasergrasp_warnings(lasergrasp_core_base)

file(GLOB CORE_SIM_SOURCES CONFIGURE_DEPENDS sim/*.cpp)
add_library(lasergrasp_core_sim STATIC ${CORE_SIM_SOURCES})
target_link_libraries(lasergrasp_core_sim
    PUBLIC lasergrasp_core_base
    PRIVATE assimp::assimp nlohmann_json::nlohmann_json opencv_imgcodecs ${PCL_KDTREE_LIBRARIES})
lasergrasp_warnings(lasergrasp_core_sim)

file(GLOB CORE_VISION_SOURCES CONFIGURE_DEPENDS vision/*.cpp)
add_library(lasergrasp_core_vision STATIC ${CORE_VISION_SOURCES})
target_link_libraries(lasergrasp_core_vision
    PUBLIC lasergrasp_core_base
    PRIVATE opencv_dnn opencv_imgcodecs nlohmann_json::nlohmann_json)
lasergrasp_warnings(lasergrasp_core_vision)

# The composed pipeline and its evaluations: every stage together.
file(GLOB CORE_PIPELINE_SOURCES CONFIGURE_DEPENDS pipeline/*.cpp)
list(REMOVE_ITEM CORE_PIPELINE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/Worker.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/HeadlessRun.cpp)
add_library(lasergrasp_core_pipeline STATIC ${CORE_PIPELINE_SOURCES})
target_link_libraries(lasergrasp_core_pipeline
    PUBLIC lasergrasp_core_base lasergrasp_core_vision lasergrasp_core_sim lasergrasp_core_pose
           lasergrasp_core_grasp
    PRIVATE nlohmann_json::nlohmann_json ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES}
            ${PCL_KDTREE_LIBRARIES})
lasergrasp_warnings(lasergrasp_core_pipeline)

# Pose estimation (template matching, registration): the heaviest PCL templates, kept apart.
file(GLOB CORE_POSE_SOURCES CONFIGURE_DEPENDS pose/*.cpp)
add_library(lasergrasp_core_pose STATIC ${CORE_POSE_SOURCES})
target_link_libraries(lasergrasp_core_pose
    PUBLIC lasergrasp_core_base
    PRIVATE nlohmann_json::nlohmann_json ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES}
            ${PCL_FILTERS_LIBRARIES} ${PCL_FEATURES_LIBRARIES} ${PCL_REGISTRATION_LIBRARIES}
            ${PCL_KDTREE_LIBRARIES} ${PCL_SEARCH_LIBRARIES} ${PCL_KEYPOINTS_LIBRARIES}
            ${PCL_RECOGNITION_LIBRARIES} FLANN::FLANN)  # FLANN: PCL finds it (batched search)
lasergrasp_warnings(lasergrasp_core_pose)

# Arm model (Kinova Jaco kinematics through orocos KDL, kept out of the public headers).
file(GLOB CORE_ARM_SOURCES CONFIGURE_DEPENDS arm/*.cpp)
add_library(lasergrasp_core_arm STATIC ${CORE_ARM_SOURCES})
target_include_directories(lasergrasp_core_arm SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(lasergrasp_core_arm PUBLIC lasergrasp_core_base lasergrasp_core_sim
                      PRIVATE ${orocos_kdl_LIBRARIES} nlohmann_json::nlohmann_json)
lasergrasp_warnings(lasergrasp_core_arm)

# Grasp planning and its outcome in the simulation: the arm model placed in the scene.
file(GLOB CORE_GRASP_SOURCES CONFIGURE_DEPENDS grasp/*.cpp)
add_library(lasergrasp_core_grasp STATIC ${CORE_GRASP_SOURCES})
target_link_libraries(lasergrasp_core_grasp
    PUBLIC lasergrasp_core_arm lasergrasp_core_sim lasergrasp_core_base)
lasergrasp_warnings(lasergrasp_core_grasp)

add_library(lasergrasp_core INTERFACE)
target_link_libraries(lasergrasp_core INTERFACE lasergrasp_core_pipeline lasergrasp_core_base
                      lasergrasp_core_sim lasergrasp_core_vision lasergrasp_core_pose
                      lasergrasp_core_arm lasergrasp_core_grasp)
add_library(lasergrasp::core ALIAS lasergrasp_core)
