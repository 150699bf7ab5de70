# GUI tests: widget tests in-process, and screenshot and argument tests of the real `lasergrasp`
# executable. They need an X display with OpenGL (Qt's offscreen platform cannot give
# QVTKOpenGLNativeWidget its context): gui_tests starts itself under xvfb-run when DISPLAY is
# unset, so plain `ctest` works as well as ctest under xvfb-run.
find_package(Qt5 5.15 REQUIRED COMPONENTS Test)

file(GLOB GUI_TEST_SOURCES CONFIGURE_DEPENDS *.cpp *.h)
# The simulated turntables live in the GUI app; their tests build them in.
add_executable(gui_tests ${GUI_TEST_SOURCES} ${CMAKE_SOURCE_DIR}/app/gui/SimulatedTurntables.cpp)
target_include_directories(gui_tests PRIVATE ${CMAKE_SOURCE_DIR}/app/gui)
set_target_properties(gui_tests PROPERTIES AUTOMOC ON)
target_link_libraries(gui_tests PRIVATE lasergrasp::ui lasergrasp_test_support Qt5::Test
                      GTest::gtest)
target_compile_definitions(gui_tests PRIVATE
    LASERGRASP_GUI_EXE="$<TARGET_FILE:lasergrasp>"
    LASERGRASP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    LASERGRASP_GUI_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output")
add_dependencies(gui_tests lasergrasp)  # the screenshot tests run the real executable
lasergrasp_warnings(gui_tests)

# RESOURCE_LOCK: each test may start its own Xvfb, and parallel `xvfb-run -a` can race for
# the same display number.
# Leak checking is off for the GUI tests in the asan preset (address and UB checks stay on):
# the GUI stack (Mesa llvmpipe, VTK, PCLVisualizer, D-Bus) keeps allocations until exit, some from
# libraries already unmapped when LeakSanitizer reports, so no suppression can name them. The
# unit tests run with leak checking on.
gtest_discover_tests(gui_tests DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS gui RESOURCE_LOCK xvfb TIMEOUT 300
               ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0;${LASERGRASP_TEST_ENVIRONMENT}")
