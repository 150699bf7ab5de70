add_executable(lasergrasp main.cpp LockstepGate.cpp LockstepGate.h)
target_link_libraries(lasergrasp PRIVATE lasergrasp::ui lasergrasp::core)
lasergrasp_warnings(lasergrasp)
