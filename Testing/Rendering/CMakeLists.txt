# Image tests of the particle mapper (VTK C++, under the X display that
# .ci/run starts) and the rendering benchmark.
function(pbvr_render_executable name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE PBVR::Rendering PBVR::Filters
    VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::RenderingCore VTK::CommonCore
    VTK::IOXML VTK::IOLegacy VTK::IOImage VTK::FiltersCore VTK::FiltersGeneral VTK::FiltersSources
    VTK::TestingRendering VTK::InteractionStyle)
  vtk_module_autoinit(TARGETS ${name}
    MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)
endfunction()

pbvr_render_executable(TestPBVRAccumulation TestPBVRAccumulation.cxx)
add_test(NAME render.accumulation COMMAND TestPBVRAccumulation)
set_tests_properties(render.accumulation PROPERTIES TIMEOUT 120 LABELS render)

pbvr_render_executable(TestPBVRSelection TestPBVRSelection.cxx)
add_test(NAME render.selection COMMAND TestPBVRSelection)
set_tests_properties(render.selection PROPERTIES TIMEOUT 120 LABELS render)
