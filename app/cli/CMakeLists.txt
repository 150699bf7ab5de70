add_executable(lasergrasp-cli main.cpp)
target_link_libraries(lasergrasp-cli PRIVATE lasergrasp::core_all CLI11::CLI11)
lasergrasp_warnings(lasergrasp-cli)
