cmake_minimum_required(VERSION 3.22)
# C is enabled because Debian's VTK config refers to MPI::MPI_C (see docs/architecture.md, platform facts).
project(LaserGrasp VERSION 0.1.0 DESCRIPTION "Assistive grasping by laser-point detection" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(LASERGRASP_BUILD_GUI "Build the Qt/VTK GUI" ON)
option(LASERGRASP_BUILD_TESTS "Build the tests" ON)
option(LASERGRASP_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; the fuzz preset)" OFF)

include(cmake/LaserGraspWarnings.cmake)
include(cmake/LaserGraspLayers.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs dnn videoio ml)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(CLI11 REQUIRED)
find_package(orocos_kdl 1.4 REQUIRED)  # arm kinematics; no imported target, only variables
find_package(fcl 0.7 REQUIRED)  # collision checking of the arm against the observed octree (octomap)
find_package(PCL 1.12 REQUIRED COMPONENTS common io filters search kdtree segmentation features registration
             keypoints recognition visualization)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenNI2 REQUIRED IMPORTED_TARGET libopenni2)  # live cameras (Xtion, Kinect v1)
include(cmake/LaserGraspRos.cmake)

configure_file(cmake/Version.h.in ${CMAKE_BINARY_DIR}/generated/lasergrasp/Version.h @ONLY)

add_subdirectory(core)
if(LASERGRASP_BUILD_GUI)
    find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets OpenGL)
    find_package(VTK REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2 RenderingCore)
    add_subdirectory(ui)
endif()
add_subdirectory(app)

# The layers, on the link closure: no stage reaches the runtime, the simulation or the
# evaluations; the runtime no simulation; the GUI neither simulation nor evaluation.
foreach(stage common sensor io cloud vision pose arm grasp)
    lasergrasp_forbid_links(lasergrasp_core_${stage}
        FORBIDDEN lasergrasp_core_runtime lasergrasp_core_sim lasergrasp_core_eval)
endforeach()
lasergrasp_forbid_links(lasergrasp_core_runtime FORBIDDEN lasergrasp_core_sim lasergrasp_core_eval)
lasergrasp_forbid_links(lasergrasp_core_sim FORBIDDEN lasergrasp_core_runtime lasergrasp_core_eval)
if(LASERGRASP_BUILD_GUI)
    lasergrasp_forbid_links(lasergrasp_ui FORBIDDEN lasergrasp_core_sim lasergrasp_core_eval)
    lasergrasp_forbid_links(lasergrasp FORBIDDEN lasergrasp_core_eval)
endif()

if(LASERGRASP_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(LASERGRASP_FUZZ)
    add_subdirectory(tests/fuzz)
endif()
