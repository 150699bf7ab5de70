cmake_minimum_required(VERSION 3.22)
# The layers of docs/architecture.md, checked on the sources' includes: each folder may include
# only the folders below it. Run as `cmake -DSOURCE_DIR=... -P CheckLayers.cmake`; fails naming
# every include that breaks a rule.
#
# Allowed folders per folder (a folder may always include itself).
set(allowed_common "")
set(allowed_params common)
set(allowed_sensor common params)
set(allowed_io common params sensor)
set(allowed_io_ros common params sensor io)
set(allowed_cloud common params sensor)
set(allowed_vision common params sensor)
set(allowed_pose common params sensor io cloud)
set(allowed_arm common params)
set(allowed_grasp common params arm)
set(allowed_runtime common params sensor io cloud vision pose arm grasp lasergrasp)
set(allowed_sim common params sensor cloud vision pose arm grasp)
set(allowed_eval common params sensor io cloud vision pose arm grasp runtime sim lasergrasp)
set(allowed_ui common params sensor io cloud vision pose arm grasp runtime lasergrasp)
set(allowed_appcommon common params sensor io cloud vision pose arm grasp runtime sim)
set(allowed_gui common params sensor io cloud vision pose arm grasp runtime sim ui lasergrasp)

# The folders checked, and the name of their rule.
set(checked core/common:common core/params:params core/sensor:sensor core/io:io core/io/ros:io_ros core/cloud:cloud
    core/vision:vision core/pose:pose core/arm:arm core/grasp:grasp core/runtime:runtime
    core/sim:sim core/eval:eval ui:ui app/common:appcommon app/gui:gui)

if(NOT SOURCE_DIR)
    message(FATAL_ERROR "give -DSOURCE_DIR=<the source tree>")
endif()

set(violations "")
set(files_checked 0)
foreach(entry IN LISTS checked)
    string(REPLACE ":" ";" parts "${entry}")
    list(GET parts 0 folder)
    list(GET parts 1 rule)
    get_filename_component(self "${folder}" NAME)
    set(allowed ${allowed_${rule}} ${self})
    list(JOIN allowed " " allowed_text)
    file(GLOB sources "${SOURCE_DIR}/${folder}/*.h" "${SOURCE_DIR}/${folder}/*.cpp")
    if(NOT sources)
        list(APPEND violations "${folder}: no sources found (is SOURCE_DIR right?)")
    endif()
    foreach(source IN LISTS sources)
        math(EXPR files_checked "${files_checked} + 1")
        file(STRINGS "${source}" includes REGEX "^[ \t]*#[ \t]*include[ \t]+\"[A-Za-z_]+/")
        foreach(line IN LISTS includes)
            string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]+\"([A-Za-z_]+)/.*" "\\1" target "${line}")
            if(NOT target IN_LIST allowed)
                file(RELATIVE_PATH relative "${SOURCE_DIR}" "${source}")
                string(STRIP "${line}" line)
                list(APPEND violations "${relative}: ${line} (${folder} may include: ${allowed_text})")
            endif()
        endforeach()
    endforeach()
endforeach()

if(violations)
    list(JOIN violations "\n  " text)
    message(FATAL_ERROR "layer rules broken:\n  ${text}")
endif()
message(STATUS "layers: ${files_checked} files follow the rules")
