# lasergrasp::ui: Qt widgets only. Links the core's runtime (frames, parameters, worker, results,
# the stages' values it draws). It names no simulation and no evaluation type: the app hands in
# the frame source and the turntables, so the GUI works with any source. The top-level
# CMakeLists.txt fails the configure if this library ever links lasergrasp_core_sim or _eval.

file(GLOB UI_SOURCES CONFIGURE_DEPENDS *.cpp *.h)
add_library(lasergrasp_ui STATIC ${UI_SOURCES})
add_library(lasergrasp::ui ALIAS lasergrasp_ui)
set_target_properties(lasergrasp_ui PROPERTIES AUTOMOC ON)
target_include_directories(lasergrasp_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(lasergrasp_ui
    PUBLIC lasergrasp_core_runtime Qt5::Widgets
           Qt5::OpenGL VTK::GUISupportQt VTK::RenderingOpenGL2 VTK::RenderingCore
    PRIVATE ${PCL_VISUALIZATION_LIBRARIES} ${PCL_COMMON_LIBRARIES})
# Registers VTK's OpenGL and Qt object factories, without which vtkRenderer::New() has no
# implementation to return.
vtk_module_autoinit(TARGETS lasergrasp_ui
    MODULES VTK::GUISupportQt VTK::RenderingOpenGL2 VTK::RenderingCore)
lasergrasp_warnings(lasergrasp_ui)
