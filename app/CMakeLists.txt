add_subdirectory(cli)
if(LASERGRASP_BUILD_GUI)
    add_subdirectory(gui)
endif()
