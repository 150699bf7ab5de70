# lasergrasp::ui: Qt widgets only. Links the core's base library (frames, parameters, worker,
# results), its vision library (the detection and lock values it draws and logs), its pipeline
# library (template capture from a turntable, the template library) and its arm and grasp
# libraries (the arm's look and link poses, the grasp plan it draws). It names no simulation
# type: the app hands in the frame source and the turntables, so the GUI works with any source.

file(GLOB UI_SOURCES CONFIGURE_DEPENDS *.cpp *.h)
add_library(lasergrasp_ui STATIC ${UI_SOURCES})
add_library(lasergrasp::ui ALIAS lasergrasp_ui)
set_target_properties(lasergrasp_ui PROPERTIES AUTOMOC ON)
target_include_directories(lasergrasp_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(lasergrasp_ui
    PUBLIC lasergrasp_core_base lasergrasp_core_vision lasergrasp_core_pipeline
           lasergrasp_core_arm lasergrasp_core_grasp Qt5::Widgets
           Qt5::OpenGL VTK::GUISupportQt VTK::RenderingOpenGL2 VTK::RenderingCore
    PRIVATE ${PCL_VISUALIZATION_LIBRARIES} ${PCL_COMMON_LIBRARIES})
# Registers VTK's OpenGL and Qt object factories, without which vtkRenderer::New() has no
# implementation to return.
vtk_module_autoinit(TARGETS lasergrasp_ui
    MODULES VTK::GUISupportQt VTK::RenderingOpenGL2 VTK::RenderingCore)
lasergrasp_warnings(lasergrasp_ui)
