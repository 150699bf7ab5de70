add_executable(lasergrasp-cli main.cpp CliOutput.cpp CliOutput.h SourceCommands.cpp SourceCommands.h)
target_link_libraries(lasergrasp-cli PRIVATE lasergrasp::core_all lasergrasp_app_common CLI11::CLI11)
lasergrasp_warnings(lasergrasp-cli)
