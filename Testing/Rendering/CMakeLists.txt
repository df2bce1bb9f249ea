# Image tests of the particle mapper (VTK C++, under the X display that
# .ci/run starts) and the rendering benchmark.
add_library(pbvr_render_scene STATIC pbvr_scene.cxx pbvr_particles.cxx)
target_link_libraries(pbvr_render_scene PUBLIC PBVR::Rendering PBVR::Filters
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::RenderingVolume VTK::IOXML VTK::IOLegacy
  VTK::IOImage VTK::FiltersGeneral VTK::FiltersCore VTK::CommonColor)
target_include_directories(pbvr_render_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
vtk_module_autoinit(TARGETS pbvr_render_scene
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)
set(PBVR_DATA ${PROJECT_SOURCE_DIR}/../shared/data)

function(pbvr_render_executable name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pbvr_render_scene)
  target_link_libraries(${name} PRIVATE PBVR::Rendering PBVR::Filters
    VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::RenderingCore VTK::CommonCore
    VTK::IOXML VTK::IOLegacy VTK::IOImage VTK::FiltersCore VTK::FiltersGeneral VTK::FiltersSources
    VTK::TestingRendering VTK::InteractionStyle)
  vtk_module_autoinit(TARGETS ${name}
    MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)
endfunction()

pbvr_render_executable(TestPBVRAccumulation TestPBVRAccumulation.cxx)
add_test(NAME render.accumulation COMMAND TestPBVRAccumulation)
add_test(NAME render.accumulation.gl COMMAND TestPBVRAccumulation)
set_tests_properties(render.accumulation.gl PROPERTIES ENVIRONMENT PBVR_RENDER_PATH=gl)
set_tests_properties(render.accumulation render.accumulation.gl PROPERTIES TIMEOUT 120 LABELS render)

pbvr_render_executable(TestPBVRSelection TestPBVRSelection.cxx)
add_test(NAME render.selection COMMAND TestPBVRSelection)
set_tests_properties(render.selection PROPERTIES TIMEOUT 120 LABELS render)

# Against VTK's ray caster; the bounds on the RMSE at R = 144 are measured
# values with a margin (docs/image-quality.md).
pbvr_render_executable(TestPBVRRayCaster TestPBVRRayCaster.cxx)
foreach(case_bound IN ITEMS "spx 0.05" "bluntfin 0.05")
  string(REPLACE " " ";" cb ${case_bound})
  list(GET cb 0 case)
  list(GET cb 1 bound)
  add_test(NAME render.raycaster.${case} COMMAND TestPBVRRayCaster ${PBVR_DATA} ${case} ${bound})
  set_tests_properties(render.raycaster.${case} PROPERTIES TIMEOUT 300 LABELS render SKIP_RETURN_CODE 77)
endforeach()
# LAYERED against EXACT on Blunt Fin: at most 1.2 times its RMSE at R = 144,
# and falling from R = 16 to 144 at least 2.4 times (R^-1/2: 3).
add_test(NAME render.raycaster.bluntfin.layered
  COMMAND TestPBVRRayCaster ${PBVR_DATA} bluntfin 0.05 layered 1.2 2.4)
set_tests_properties(render.raycaster.bluntfin.layered PROPERTIES TIMEOUT 300 LABELS render SKIP_RETURN_CODE 77)

# The paper's isosurface case: no holes with LAYERED and EXACT, holes with
# PREVIOUS (the bounds are measured fractions with a margin; docs/image-quality.md).
pbvr_render_executable(TestPBVRIsosurface TestPBVRIsosurface.cxx)
add_test(NAME render.isosurface COMMAND TestPBVRIsosurface 0.98 0.80)
set_tests_properties(render.isosurface PROPERTIES TIMEOUT 300 LABELS render)

# Baseline images (Testing/Data/Baseline; regenerate with --generate), with
# either path drawing the passes (under Xvfb's llvmpipe the automatic choice
# is the CPU; .gl forces OpenGL), and the two paths against each other
# (RMSE at most 0.01; docs/cpu-rendering.md).
pbvr_render_executable(TestPBVRBaseline TestPBVRBaseline.cxx)
foreach(case IN ITEMS spx-peak-r64 bluntfin-smooth-r64 bluntfin-smooth-r1 sphere-r64)
  set(baseline ${PROJECT_SOURCE_DIR}/Testing/Data/Baseline/${case}.png)
  add_test(NAME render.baseline.${case}
    COMMAND TestPBVRBaseline ${PBVR_DATA} ${case} ${baseline} ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME render.baseline.${case}.gl
    COMMAND TestPBVRBaseline ${PBVR_DATA} ${case} ${baseline} ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(render.baseline.${case}.gl PROPERTIES ENVIRONMENT PBVR_RENDER_PATH=gl)
  add_test(NAME render.paths.${case}
    COMMAND TestPBVRBaseline ${PBVR_DATA} ${case} ${baseline} ${CMAKE_CURRENT_BINARY_DIR} --paths 0.01)
  set_tests_properties(render.baseline.${case} render.baseline.${case}.gl render.paths.${case}
    PROPERTIES TIMEOUT 300 LABELS render SKIP_RETURN_CODE 77 FAIL_REGULAR_EXPRESSION "FAILED")
endforeach()

pbvr_render_executable(TestPBVRConvergence TestPBVRConvergence.cxx)
add_test(NAME render.convergence COMMAND TestPBVRConvergence 3.3 4.7)
# LAYERED with N = 2,000 converges the same way; the paper's mode, whose
# passes share each cell's pre-generated particles, does not (2.9 from 16 to
# 64): the control that shows the test can tell.
add_test(NAME render.convergence.layered COMMAND TestPBVRConvergence 3.3 4.7 layered 2000)
add_test(NAME render.convergence.layered-paper COMMAND TestPBVRConvergence 3.3 4.7 layered-paper 2000)
set_tests_properties(render.convergence.layered-paper PROPERTIES WILL_FAIL TRUE)
set_tests_properties(render.convergence render.convergence.layered render.convergence.layered-paper
  PROPERTIES TIMEOUT 300 LABELS render)

# The rendering benchmarks (docs/rendering.md, docs/cpu-rendering.md); not tests.
pbvr_render_executable(pbvr-render-bench pbvr_render_bench.cxx)
pbvr_render_executable(pbvr-frame-bench pbvr_frame_bench.cxx)

pbvr_render_executable(TestPBVRInput TestPBVRInput.cxx)
add_test(NAME render.input COMMAND TestPBVRInput)
add_test(NAME render.input.gl COMMAND TestPBVRInput)
set_tests_properties(render.input.gl PROPERTIES ENVIRONMENT PBVR_RENDER_PATH=gl)
set_tests_properties(render.input render.input.gl PROPERTIES TIMEOUT 120 LABELS render)
