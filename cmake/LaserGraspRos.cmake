# ROS 1 from Debian's packages (librosbag-dev, libsensor-msgs-dev), without catkin: Debian
# ships no CMake configs for rosbag_storage, and its pluginlib/class_loader headers (which
# rosbag/bag.h includes) sit in ROS 2 style nested folders. Defines the INTERFACE target
# lasergrasp_ros and the option LASERGRASP_WITH_ROS (ON when everything is found).

find_path(LASERGRASP_ROSBAG_INCLUDE rosbag/bag.h)
find_path(LASERGRASP_SENSOR_MSGS_INCLUDE sensor_msgs/Image.h)
set(lasergrasp_ros_nested_includes "")
foreach(package pluginlib class_loader rcpputils rcutils ament_index_cpp)
    find_path(LASERGRASP_ROS_${package}_INCLUDE ${package} PATH_SUFFIXES ${package} NO_CACHE)
    if(EXISTS /usr/include/${package}/${package})
        list(APPEND lasergrasp_ros_nested_includes /usr/include/${package})
    endif()
endforeach()
set(lasergrasp_ros_libraries "")
foreach(library rosbag_storage roscpp_serialization rostime cpp_common console_bridge
                boost_filesystem ament_index_cpp class_loader rcutils)
    find_library(LASERGRASP_ROS_LIB_${library} ${library})
    if(LASERGRASP_ROS_LIB_${library})
        list(APPEND lasergrasp_ros_libraries ${LASERGRASP_ROS_LIB_${library}})
    endif()
endforeach()

set(lasergrasp_ros_found OFF)
if(LASERGRASP_ROSBAG_INCLUDE AND LASERGRASP_SENSOR_MSGS_INCLUDE AND LASERGRASP_ROS_LIB_rosbag_storage
   AND EXISTS /usr/include/pluginlib/pluginlib/class_loader.hpp)
    set(lasergrasp_ros_found ON)
endif()
option(LASERGRASP_WITH_ROS "Read ROS 1 bags (needs librosbag-dev, libsensor-msgs-dev)"
       ${lasergrasp_ros_found})
if(LASERGRASP_WITH_ROS AND NOT lasergrasp_ros_found)
    message(FATAL_ERROR "LASERGRASP_WITH_ROS is ON but rosbag or sensor_msgs was not found: "
                        "install librosbag-dev libsensor-msgs-dev")
endif()

add_library(lasergrasp_ros INTERFACE)
if(LASERGRASP_WITH_ROS)
    target_include_directories(lasergrasp_ros SYSTEM INTERFACE ${LASERGRASP_ROSBAG_INCLUDE}
                               ${lasergrasp_ros_nested_includes})
    target_link_libraries(lasergrasp_ros INTERFACE ${lasergrasp_ros_libraries})
    target_compile_definitions(lasergrasp_ros INTERFACE LASERGRASP_WITH_ROS)
    message(STATUS "LaserGrasp: ROS 1 bags on")
else()
    message(STATUS "LaserGrasp: ROS 1 bags off (install librosbag-dev libsensor-msgs-dev)")
endif()
