# What both executables share: opening the source a user names.
add_library(lasergrasp_app_common STATIC SourceOpening.cpp SourceOpening.h)
target_include_directories(lasergrasp_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lasergrasp_app_common PUBLIC lasergrasp::core)
lasergrasp_warnings(lasergrasp_app_common)
