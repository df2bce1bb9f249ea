# Image tests of the particle mapper (VTK C++, under the X display that
# .ci/run starts) and the rendering benchmark.
add_library(pbvr_render_scene STATIC pbvr_scene.cxx pbvr_particles.cxx)
target_link_libraries(pbvr_render_scene PUBLIC PBVR::Rendering PBVR::Filters
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::RenderingVolume VTK::IOXML VTK::IOLegacy
  VTK::IOImage VTK::FiltersGeneral VTK::FiltersCore VTK::CommonColor)
target_include_directories(pbvr_render_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
vtk_module_autoinit(TARGETS pbvr_render_scene
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)
set(PBVR_DATA ${PBVR_DATA_DIR})

# A test of a public dataset's own figures (its baseline image, its measured
# bound): where PBVR_DATA_DIR lacks the file it is skipped, and says why.
function(pbvr_dataset_test name file why)
  if(EXISTS ${PBVR_DATA}/${file})
    add_test(NAME ${name} COMMAND ${ARGN})
  else()
    add_test(NAME ${name} COMMAND /bin/sh -c "echo \"$1\"; exit 77" sh "SKIP: needs ${PBVR_DATA}/${file} for ${why}")
  endif()
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
endfunction()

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

# The lookup-table sampler the filter and the mapper share, entry by entry.
pbvr_render_executable(TestPBVRColorTable TestPBVRColorTable.cxx)
add_test(NAME render.color_table COMMAND TestPBVRColorTable)
set_tests_properties(render.color_table PROPERTIES TIMEOUT 60 LABELS render)

# PrintSelf of the filter and the mapper prints every setting.
pbvr_render_executable(TestPBVRPrintSelf TestPBVRPrintSelf.cxx)
add_test(NAME render.print_self COMMAND TestPBVRPrintSelf)
set_tests_properties(render.print_self PROPERTIES TIMEOUT 60 LABELS render)

# Against VTK's ray caster; the bounds on the RMSE at R = 144 are measured
# values with a margin (docs/image-quality.md).
pbvr_render_executable(TestPBVRRayCaster TestPBVRRayCaster.cxx)
foreach(case_bound IN ITEMS "spx 0.05 spx.vtu SPX" "bluntfin 0.05 bluntfin_tets.vtu Blunt_Fin")
  string(REPLACE " " ";" cb ${case_bound})
  list(GET cb 0 case)
  list(GET cb 1 bound)
  list(GET cb 2 file)
  list(GET cb 3 title)
  string(REPLACE "_" " " title ${title})
  pbvr_dataset_test(render.raycaster.${case} ${file}
    "${title}'s measured RMSE bound against the ray caster at R = 144 (docs/image-quality.md)"
    TestPBVRRayCaster ${PBVR_DATA} ${case} ${bound})
  set_tests_properties(render.raycaster.${case} PROPERTIES TIMEOUT 300 LABELS render)
endforeach()
# LAYERED against EXACT on Blunt Fin: at most 1.2 times its RMSE at R = 144,
# and falling from R = 16 to 144 at least 2.4 times (R^-1/2: 3).
pbvr_dataset_test(render.raycaster.bluntfin.layered bluntfin_tets.vtu
  "Blunt Fin's measured LAYERED-to-EXACT RMSE ratio and fall from R = 16 to 144 (docs/image-quality.md)"
  TestPBVRRayCaster ${PBVR_DATA} bluntfin 0.05 layered 1.2 2.4)
set_tests_properties(render.raycaster.bluntfin.layered PROPERTIES TIMEOUT 300 LABELS render)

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
# sphere-r64 is a distance field the test makes; the others are public
# datasets' pictures, skipped without them.
foreach(case IN ITEMS spx-peak-r64 bluntfin-smooth-r64 bluntfin-smooth-r1 sphere-r64)
  set(baseline ${PROJECT_SOURCE_DIR}/Testing/Data/Baseline/${case}.png)
  if(case MATCHES "^spx")
    set(file spx.vtu)
    set(title SPX)
  elseif(case MATCHES "^bluntfin")
    set(file bluntfin_tets.vtu)
    set(title "Blunt Fin")
  else()
    set(file "")
  endif()
  foreach(test IN ITEMS baseline.${case} baseline.${case}.gl paths.${case})
    set(extra)
    set(why "${title}'s baseline image Testing/Data/Baseline/${case}.png")
    if(test MATCHES "^paths")
      set(extra --paths 0.01)
      set(why "the CPU and OpenGL paths' RMSE bound measured on ${title}'s baseline scene ${case} (docs/cpu-rendering.md)")
    endif()
    set(command TestPBVRBaseline ${PBVR_DATA} ${case} ${baseline} ${CMAKE_CURRENT_BINARY_DIR} ${extra})
    if(file)
      pbvr_dataset_test(render.${test} ${file} "${why}" ${command})
    else()
      add_test(NAME render.${test} COMMAND ${command})
    endif()
  endforeach()
  set_tests_properties(render.baseline.${case}.gl PROPERTIES ENVIRONMENT PBVR_RENDER_PATH=gl)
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

pbvr_kept_passes_only()
