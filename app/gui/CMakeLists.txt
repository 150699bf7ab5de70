add_executable(lasergrasp main.cpp SimulatedTurntables.cpp SimulatedTurntables.h)
target_link_libraries(lasergrasp PRIVATE lasergrasp::ui lasergrasp::core lasergrasp_app_common)
lasergrasp_warnings(lasergrasp)
