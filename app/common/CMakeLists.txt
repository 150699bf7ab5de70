# What both executables share: opening the source a user names, the allocator's settings.
add_library(lasergrasp_app_common STATIC SourceOpening.cpp SourceOpening.h
    FreedMemory.cpp FreedMemory.h)
target_include_directories(lasergrasp_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lasergrasp_app_common PUBLIC lasergrasp::core)
lasergrasp_warnings(lasergrasp_app_common)
