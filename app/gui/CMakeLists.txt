add_executable(lasergrasp main.cpp)
target_link_libraries(lasergrasp PRIVATE lasergrasp::ui lasergrasp::core)
lasergrasp_warnings(lasergrasp)
