# The filter driven from pvpython and pvbatch, as a user would.
find_program(PBVR_PVPYTHON pvpython)
find_program(PBVR_PVBATCH pvbatch)
foreach(exe IN ITEMS PVPYTHON PVBATCH)
  if(PBVR_${exe})
    string(TOLOWER ${exe} name)
    add_test(NAME filter.${name}
      COMMAND ${PBVR_${exe}} ${CMAKE_CURRENT_SOURCE_DIR}/test_filter.py
              $<TARGET_FILE:PBVR> $<TARGET_FILE:pbvr-bench> ${PBVR_DATA_DIR})
    set_tests_properties(filter.${name} PROPERTIES TIMEOUT 300 LABELS filter)
  endif()
endforeach()

# The filter's defaults: the array's own transfer functions, shown as PBVR.
if(PBVR_PVPYTHON)
  add_test(NAME filter.defaults
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_filter_defaults.py $<TARGET_FILE:PBVR>)
  set_tests_properties(filter.defaults PROPERTIES TIMEOUT 120 LABELS filter
    PASS_REGULAR_EXPRESSION "PBVR_FILTER_DEFAULTS_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
endif()

# The PBVR representation from pvpython and pvbatch.
foreach(exe IN ITEMS PVPYTHON PVBATCH)
  if(PBVR_${exe})
    string(TOLOWER ${exe} name)
    add_test(NAME representation.${name}
      COMMAND ${PBVR_${exe}} ${CMAKE_CURRENT_SOURCE_DIR}/test_representation.py
              $<TARGET_FILE:PBVR> ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(representation.${name} PROPERTIES TIMEOUT 300 LABELS render
      PASS_REGULAR_EXPRESSION "PBVR_REPRESENTATION_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
  endif()
endforeach()

# Progressive passes, on both paths: equal to one-shot, restarted by a
# camera move, the noise target, memory flat in R.
if(PBVR_PVPYTHON)
  foreach(path CPU OpenGL)
    set(name render.progressive)
    if(path STREQUAL "OpenGL")
      set(name render.progressive.gl)
    endif()
    add_test(NAME ${name}
      COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_progressive.py
              $<TARGET_FILE:PBVR> ${CMAKE_CURRENT_BINARY_DIR} ${path})
    set_tests_properties(${name} PROPERTIES TIMEOUT 300 LABELS render
      PASS_REGULAR_EXPRESSION "PBVR_PROGRESSIVE_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
  endforeach()
endif()

# The view deciding what is sampled: orbits, zooms, pans, one eighth, and
# SPX's brightness across zooms (skipped without PBVR_DATA_DIR/spx.vtu).
if(PBVR_PVPYTHON)
  add_test(NAME representation.view
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_view_sampling.py
            $<TARGET_FILE:PBVR> ${CMAKE_CURRENT_BINARY_DIR} ${PBVR_DATA_DIR})
  set_tests_properties(representation.view PROPERTIES TIMEOUT 300 LABELS render
    PASS_REGULAR_EXPRESSION "PBVR_VIEW_SAMPLING_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
endif()

if(PBVR_PVPYTHON AND PBVR_PVBATCH)
  add_test(NAME main.picture
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_picture.py
            ${PBVR_PVBATCH} $<TARGET_FILE:PBVR> ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(main.picture PROPERTIES TIMEOUT 300 LABELS filter)
endif()

# The GUI: paraview exits 0 whatever happens, so the output decides.
find_program(PBVR_PARAVIEW paraview)
if(PBVR_PARAVIEW)
  add_test(NAME gui.filter
    COMMAND ${PBVR_PARAVIEW} --plugin-search-paths=$<TARGET_FILE_DIR:PBVR> --plugins=PBVR
            --script=${CMAKE_CURRENT_SOURCE_DIR}/gui_filter.py --exit)
  set_tests_properties(gui.filter PROPERTIES TIMEOUT 300 LABELS gui
    PASS_REGULAR_EXPRESSION "PBVR_GUI_OK"
    FAIL_REGULAR_EXPRESSION "PBVR_GUI_FAIL;Traceback")
endif()

# The representation combo box, by XML playback of the GUI (--dr: no welcome
# dialog, which would block the playback).
if(PBVR_PARAVIEW)
  configure_file(gui_representation.xml.in gui_representation.xml @ONLY)
  add_test(NAME gui.representation
    COMMAND ${PBVR_PARAVIEW} --dr --plugin-search-paths=$<TARGET_FILE_DIR:PBVR> --plugins=PBVR
            --script=${CMAKE_CURRENT_SOURCE_DIR}/gui_representation_setup.py
            --test-script=${CMAKE_CURRENT_BINARY_DIR}/gui_representation.xml --exit)
  set_tests_properties(gui.representation PROPERTIES TIMEOUT 300 LABELS gui
    PASS_REGULAR_EXPRESSION "PBVR_GUI_REPRESENTATION_OK"
    FAIL_REGULAR_EXPRESSION "PBVR_GUI_FAIL;Traceback;Success =  false")
endif()

# The meshes the synthetic variants of the GUI and MPI tests read in place of
# SPX and Blunt Fin (make_meshes.py: pbvr-make-mesh's Marschner-Lobb field
# under a Gaussian peak), made again by the fixture before them.
set(PBVR_MESHES ${CMAKE_CURRENT_BINARY_DIR}/meshes)
if(PBVR_PVPYTHON)
  add_test(NAME synthetic.meshes
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/make_meshes.py $<TARGET_FILE:pbvr-make-mesh> ${PBVR_MESHES})
  set_tests_properties(synthetic.meshes PROPERTIES TIMEOUT 60 FIXTURES_SETUP pbvr_meshes
    PASS_REGULAR_EXPRESSION "PBVR_MESHES_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
endif()

# Composite data as input (test_composite.py): disk_out_ref.ex2 by the IOSS
# reader against ExodusIIReader (skipped without PBVR_DATA_DIR's file), a
# .vtpc and a .vtpd written from peak-16.vtu against the plain grid, nested
# multiblocks with blocks that have no 3D cell; over 2 MPI ranks, a .vtpc
# against 1 rank (test_composite_mpi.py); in the GUI, File > Open of a .vtpc
# and PBVR picked by XML playback (gui_composite.xml).
if(PBVR_PVPYTHON)
  foreach(case IN ITEMS exodus vtpc mixed)
    set(where ${PBVR_MESHES}/peak-16.vtu)
    if(case STREQUAL "exodus")
      set(where ${PBVR_DATA_DIR})
    endif()
    add_test(NAME composite.${case}
      COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_composite.py
              $<TARGET_FILE:PBVR> ${CMAKE_CURRENT_BINARY_DIR}/composite_${case} ${case} ${where})
    set_tests_properties(composite.${case} PROPERTIES TIMEOUT 120 LABELS render SKIP_RETURN_CODE 77
      PASS_REGULAR_EXPRESSION "PBVR_COMPOSITE_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
    if(NOT case STREQUAL "exodus")
      set_tests_properties(composite.${case} PROPERTIES FIXTURES_REQUIRED pbvr_meshes)
    endif()
  endforeach()
endif()
find_program(PBVR_MPIEXEC mpiexec)
if(PBVR_PVPYTHON AND PBVR_PVBATCH AND PBVR_MPIEXEC)
  add_test(NAME mpi.composite
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_composite_mpi.py $<TARGET_FILE:PBVR>
            ${PBVR_MPIEXEC} ${PBVR_PVBATCH} ${CMAKE_CURRENT_BINARY_DIR}/mpi_composite
            ${PBVR_MESHES}/peak-16.vtpc scalar)
  set_tests_properties(mpi.composite PROPERTIES TIMEOUT 300 LABELS mpi SKIP_RETURN_CODE 77
    FIXTURES_REQUIRED pbvr_meshes
    PASS_REGULAR_EXPRESSION "PBVR_COMPOSITE_MPI_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
endif()
if(PBVR_PARAVIEW)
  configure_file(gui_composite.xml.in gui_composite.xml @ONLY)
  add_test(NAME gui.composite
    COMMAND ${PBVR_PARAVIEW} --dr --plugin-search-paths=$<TARGET_FILE_DIR:PBVR> --plugins=PBVR
            --test-script=${CMAKE_CURRENT_BINARY_DIR}/gui_composite.xml --exit)
  set_tests_properties(gui.composite PROPERTIES TIMEOUT 300 LABELS gui FIXTURES_REQUIRED pbvr_meshes
    ENVIRONMENT "PBVR_GUI_DIR=${CMAKE_CURRENT_BINARY_DIR}/gui_composite"
    PASS_REGULAR_EXPRESSION "PBVR_GUI_COMPOSITE_OK"
    FAIL_REGULAR_EXPRESSION "PBVR_GUI_FAIL;Traceback;Success =  false;event FAILED;Couldn.t find object")
endif()

# A time series in the GUI (gui_time_steps.xml): File > Open of a .pvd, PBVR,
# Play and Play again in the VCR toolbar; the second play draws the kept steps.
if(PBVR_PARAVIEW)
  configure_file(gui_time_steps.xml.in gui_time_steps.xml @ONLY)
  add_test(NAME gui.progressive.time_steps
    COMMAND ${PBVR_PARAVIEW} --dr --plugin-search-paths=$<TARGET_FILE_DIR:PBVR> --plugins=PBVR
            --test-script=${CMAKE_CURRENT_BINARY_DIR}/gui_time_steps.xml --exit)
  set_tests_properties(gui.progressive.time_steps PROPERTIES TIMEOUT 300 LABELS gui FIXTURES_REQUIRED pbvr_meshes
    ENVIRONMENT "PBVR_GUI_DIR=${CMAKE_CURRENT_BINARY_DIR}/gui_time_steps"
    PASS_REGULAR_EXPRESSION "PBVR_GUI_TIME_STEPS_OK"
    FAIL_REGULAR_EXPRESSION "PBVR_GUI_FAIL;Traceback;Success =  false;event FAILED;Couldn.t find object")
endif()

# Structured data as input (test_structured.py): ParaView's Wavelet as image
# data, a structured and a rectilinear grid, each against its cells
# tetrahedralised and against ParaView's Volume; in the GUI, a Wavelet
# source, Apply and PBVR picked by XML playback (gui_structured.xml).
if(PBVR_PVPYTHON)
  add_test(NAME structured
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_structured.py
            $<TARGET_FILE:PBVR> ${CMAKE_CURRENT_BINARY_DIR}/structured)
  set_tests_properties(structured PROPERTIES TIMEOUT 120 LABELS render
    PASS_REGULAR_EXPRESSION "PBVR_STRUCTURED_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
endif()
if(PBVR_PARAVIEW)
  configure_file(gui_structured.xml.in gui_structured.xml @ONLY)
  add_test(NAME gui.structured
    COMMAND ${PBVR_PARAVIEW} --dr --plugin-search-paths=$<TARGET_FILE_DIR:PBVR> --plugins=PBVR
            --test-script=${CMAKE_CURRENT_BINARY_DIR}/gui_structured.xml --exit)
  set_tests_properties(gui.structured PROPERTIES TIMEOUT 300 LABELS gui
    ENVIRONMENT "PBVR_GUI_DIR=${CMAKE_CURRENT_BINARY_DIR}/gui_structured"
    PASS_REGULAR_EXPRESSION "PBVR_GUI_STRUCTURED_OK"
    FAIL_REGULAR_EXPRESSION "PBVR_GUI_FAIL;Traceback;Success =  false;event FAILED;Couldn.t find object")
endif()

# Colour by one array, opacity by another (test_opacity_array.py):
# UseSeparateOpacityArray on peak-16-position.vtu against ParaView's Volume
# with the same settings, the picture unchanged with it off; in the GUI, Use
# Separate Opacity Array ticked and the array picked by XML playback
# (gui_opacity_array.xml).
if(PBVR_PVPYTHON)
  add_test(NAME opacity.array
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_opacity_array.py
            $<TARGET_FILE:PBVR> ${PBVR_MESHES}/peak-16-position.vtu ${CMAKE_CURRENT_BINARY_DIR}/opacity_array)
  set_tests_properties(opacity.array PROPERTIES TIMEOUT 120 LABELS render FIXTURES_REQUIRED pbvr_meshes
    PASS_REGULAR_EXPRESSION "PBVR_OPACITY_ARRAY_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
endif()

if(PBVR_PARAVIEW)
  configure_file(gui_opacity_array.xml.in gui_opacity_array.xml @ONLY)
  add_test(NAME gui.opacity_array
    COMMAND ${PBVR_PARAVIEW} --dr --plugin-search-paths=$<TARGET_FILE_DIR:PBVR> --plugins=PBVR
            --test-script=${CMAKE_CURRENT_BINARY_DIR}/gui_opacity_array.xml --exit)
  set_tests_properties(gui.opacity_array PROPERTIES TIMEOUT 300 LABELS gui FIXTURES_REQUIRED pbvr_meshes
    ENVIRONMENT "PBVR_GUI_DIR=${CMAKE_CURRENT_BINARY_DIR}/gui_opacity_array"
    PASS_REGULAR_EXPRESSION "PBVR_GUI_OPACITY_SEPARATE_OK"
    FAIL_REGULAR_EXPRESSION "PBVR_GUI_FAIL;Traceback;Success =  false;event FAILED;Couldn.t find object")
endif()

# The GUI tests that open a mesh: on SPX where PBVR_DATA_DIR has it (gui.NAME)
# and always on the synthetic mesh, peak-16.vtu (gui.NAME.synthetic), each
# with its own baseline where it compares with one.
set(pbvr_gui_meshes)
if(EXISTS ${PBVR_DATA_DIR}/spx.vtu)
  list(APPEND pbvr_gui_meshes "spx|${PBVR_DATA_DIR}/spx.vtu|density|gui-spx-pbvr.png|")
endif()
list(APPEND pbvr_gui_meshes "synthetic|${PBVR_MESHES}/peak-16.vtu|scalar|gui-synthetic-pbvr.png|.synthetic")
function(pbvr_gui_test name xml pass mesh)
  string(REPLACE "|" ";" m "${mesh}")
  list(GET m 1 file)
  list(GET m 2 array)
  list(GET m 3 baseline)
  list(GET m 4 suffix)
  string(REPLACE "." "_" dir "gui_${name}${suffix}")
  add_test(NAME gui.${name}${suffix}
    COMMAND ${PBVR_PARAVIEW} --dr --plugin-search-paths=$<TARGET_FILE_DIR:PBVR> --plugins=PBVR
            --script=${CMAKE_CURRENT_SOURCE_DIR}/gui_pbvr_setup.py
            --test-script=${CMAKE_CURRENT_BINARY_DIR}/${xml} --exit)
  set_tests_properties(gui.${name}${suffix} PROPERTIES TIMEOUT 300 LABELS gui
    ENVIRONMENT "PBVR_GUI_DATA=${file};PBVR_GUI_ARRAY=${array};PBVR_GUI_DIR=${CMAKE_CURRENT_BINARY_DIR}/${dir};PBVR_PROGRESS_LOG=${CMAKE_CURRENT_BINARY_DIR}/${dir}/progress-bar.txt;PBVR_GUI_BASELINE=${PROJECT_SOURCE_DIR}/Testing/Data/Baseline/${baseline}"
    PASS_REGULAR_EXPRESSION "${pass}"
    SKIP_REGULAR_EXPRESSION "PBVR_GUI_SKIP"
    FAIL_REGULAR_EXPRESSION "PBVR_GUI_FAIL;Traceback;Success =  false;event FAILED;Couldn.t find object")
  if(suffix)
    set_tests_properties(gui.${name}${suffix} PROPERTIES FIXTURES_REQUIRED pbvr_meshes)
  endif()
endfunction()

if(PBVR_PARAVIEW)
  # The mesh opened, then PBVR picked, a colour-map edit, a preset and a
  # custom rescale (opacity too) done in the GUI by XML playback, each checked
  # from the Python shell (gui_pbvr_check.py): picture, NumberOfSamplings, a
  # baseline.
  configure_file(gui_pbvr.xml.in gui_pbvr.xml @ONLY)
  # The Sampling Method combo box in the properties panel, clicked to Layered
  # and to Layered (paper) by XML playback: each click samples again and draws.
  configure_file(gui_sampling_method.xml.in gui_sampling_method.xml @ONLY)
  # The mouse in the render view: a right-button drag zooms in and the still
  # frame samples for the view; a left-button drag orbits and samples nothing.
  configure_file(gui_view_zoom.xml.in gui_view_zoom.xml @ONLY)
  # Progressive passes in the GUI: with nothing clicked the passes rise and
  # the noise falls until finished; a mouse drag starts them again.
  configure_file(gui_progressive.xml.in gui_progressive.xml @ONLY)
  foreach(mesh IN LISTS pbvr_gui_meshes)
    pbvr_gui_test(pbvr gui_pbvr.xml "PBVR_GUI_PBVR_OK" "${mesh}")
    pbvr_gui_test(sampling_method gui_sampling_method.xml "PBVR_GUI_SAMPLING_OK" "${mesh}")
    pbvr_gui_test(view_zoom gui_view_zoom.xml "PBVR_GUI_VIEW_OK" "${mesh}")
    pbvr_gui_test(progressive gui_progressive.xml "PBVR_GUI_PROGRESSIVE_OK" "${mesh}")
  endforeach()
endif()

# Distributed sampling and rendering under ParaView's MPI (pvbatch), 1, 2 and
# 4 ranks, and a pvserver of 2 ranks driven from pvpython: on SPX and Blunt
# Fin where PBVR_DATA_DIR has them (mpi.pvbatch, mpi.pvserver), and always on
# the synthetic meshes (mpi.pvbatch.synthetic, mpi.pvserver.synthetic).
find_program(PBVR_MPIEXEC mpiexec)
find_program(PBVR_PVSERVER pvserver)
set(pbvr_mpi_meshes)
if(EXISTS ${PBVR_DATA_DIR}/spx.vtu AND EXISTS ${PBVR_DATA_DIR}/bluntfin_tets.vtu)
  list(APPEND pbvr_mpi_meshes "|${CMAKE_CURRENT_BINARY_DIR}|${PBVR_DATA_DIR}/spx.vtu|density|4|${PBVR_DATA_DIR}/bluntfin_tets.vtu|Density|3")
endif()
list(APPEND pbvr_mpi_meshes ".synthetic|${CMAKE_CURRENT_BINARY_DIR}/mpi_synthetic|${PBVR_MESHES}/peak-16.vtu|scalar|4|${PBVR_MESHES}/peak-10.vtu|scalar|3")
foreach(mesh IN LISTS pbvr_mpi_meshes)
  string(REPLACE "|" ";" m "${mesh}")
  list(GET m 0 suffix)
  list(GET m 1 out)
  list(SUBLIST m 2 6 cases)
  list(GET m 2 first)
  list(GET m 3 first_array)
  if(PBVR_PVPYTHON AND PBVR_PVBATCH AND PBVR_MPIEXEC)
    add_test(NAME mpi.pvbatch${suffix}
      COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi.py
              $<TARGET_FILE:PBVR> ${PBVR_MPIEXEC} ${PBVR_PVBATCH} ${out} ${cases})
    set_tests_properties(mpi.pvbatch${suffix} PROPERTIES TIMEOUT 600 LABELS mpi SKIP_RETURN_CODE 77
      PASS_REGULAR_EXPRESSION "PBVR_MPI_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
  endif()
  if(PBVR_PVPYTHON AND PBVR_PVSERVER AND PBVR_MPIEXEC)
    add_test(NAME mpi.pvserver${suffix}
      COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_pvserver.py
              $<TARGET_FILE:PBVR> ${PBVR_MPIEXEC} ${PBVR_PVSERVER} ${first} ${first_array} ${out})
    set_tests_properties(mpi.pvserver${suffix} PROPERTIES TIMEOUT 300 LABELS mpi SKIP_RETURN_CODE 77
      PASS_REGULAR_EXPRESSION "PBVR_PVSERVER_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
  endif()
  if(suffix)
    foreach(t IN ITEMS mpi.pvbatch${suffix} mpi.pvserver${suffix})
      if(TEST ${t})
        set_tests_properties(${t} PROPERTIES FIXTURES_REQUIRED pbvr_meshes)
      endif()
    endforeach()
  endif()
endforeach()

# Progressive passes under MPI: composited and gathered, the 1-rank picture.
if(PBVR_PVPYTHON AND PBVR_PVBATCH AND PBVR_MPIEXEC)
  add_test(NAME mpi.progressive
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_progressive.py
            $<TARGET_FILE:PBVR> ${PBVR_MPIEXEC} ${PBVR_PVBATCH} ${CMAKE_CURRENT_BINARY_DIR}/mpi_progressive
            ${PBVR_MESHES}/peak-16.vtu scalar 4)
  set_tests_properties(mpi.progressive PROPERTIES TIMEOUT 600 LABELS mpi SKIP_RETURN_CODE 77
    FIXTURES_REQUIRED pbvr_meshes
    PASS_REGULAR_EXPRESSION "PBVR_MPI_PROGRESSIVE_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
endif()

# A time series' kept steps on 2 ranks (test_time_steps.py under pvbatch):
# the ranks agree on every kept step, and the pictures are those of the
# first play.
if(PBVR_PVBATCH AND PBVR_MPIEXEC)
  add_test(NAME mpi.progressive.time_steps
    COMMAND ${PBVR_MPIEXEC} --allow-run-as-root --oversubscribe -np 2 ${PBVR_PVBATCH}
            ${CMAKE_CURRENT_SOURCE_DIR}/test_time_steps.py $<TARGET_FILE:PBVR>
            ${CMAKE_CURRENT_BINARY_DIR}/mpi_time_steps ${PBVR_MESHES}/peak-16-series.pvd)
  set_tests_properties(mpi.progressive.time_steps PROPERTIES TIMEOUT 300 LABELS mpi
    FIXTURES_REQUIRED pbvr_meshes
    PASS_REGULAR_EXPRESSION "PBVR_TIME_STEPS_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
endif()

# Automatic Parallel Rendering where one rank holds nearly every particle.
if(PBVR_PVPYTHON AND PBVR_PVBATCH AND PBVR_MPIEXEC)
  add_test(NAME mpi.parallel_choice
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_parallel_choice.py
            $<TARGET_FILE:PBVR> ${PBVR_MPIEXEC} ${PBVR_PVBATCH})
  set_tests_properties(mpi.parallel_choice PROPERTIES TIMEOUT 300 LABELS mpi
    PASS_REGULAR_EXPRESSION "PBVR_MPI_PARALLEL_CHOICE_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
endif()

# Higher-order and polyhedral cells (test_higher_order.py, meshes made by
# pbvr_higher_order.py): Lagrange cells of order 4 and every quadratic type
# against a fine linear mesh of the same bend and field; hexahedra written as
# polyhedra (whole, and cut into prisms) against the same cells as hexahedra.
if(PBVR_PVPYTHON)
  foreach(case IN ITEMS lagrange quadratic quadratic-wedge-pyramid polyhedra)
    add_test(NAME cells.${case}
      COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_higher_order.py
              $<TARGET_FILE:PBVR> ${CMAKE_CURRENT_BINARY_DIR}/cells_${case} ${case})
    set_tests_properties(cells.${case} PROPERTIES TIMEOUT 120 LABELS render
      PASS_REGULAR_EXPRESSION "PBVR_HIGHER_ORDER_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
  endforeach()
endif()

# A time series played twice with ParaView's animation cache: each cached
# step draws its own particles, refined only where they are the last sampled.
if(PBVR_PVPYTHON)
  add_test(NAME render.progressive.time_series
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_time_series.py
            $<TARGET_FILE:PBVR> ${CMAKE_CURRENT_BINARY_DIR}/time_series ${PBVR_MESHES}/peak-16-series.pvd)
  set_tests_properties(render.progressive.time_series PROPERTIES TIMEOUT 300 LABELS render
    FIXTURES_REQUIRED pbvr_meshes
    PASS_REGULAR_EXPRESSION "PBVR_TIME_SERIES_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
endif()

# A time series' steps kept by the representation itself (ParaView's cache
# off): a second play samples nothing; edits keep or empty them; the budget.
# The same on 2 ranks (mpi.progressive.time_steps, below).
if(PBVR_PVPYTHON)
  add_test(NAME render.progressive.time_steps
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_time_steps.py
            $<TARGET_FILE:PBVR> ${CMAKE_CURRENT_BINARY_DIR}/time_steps ${PBVR_MESHES}/peak-16-series.pvd)
  set_tests_properties(render.progressive.time_steps PROPERTIES TIMEOUT 300 LABELS render
    FIXTURES_REQUIRED pbvr_meshes
    PASS_REGULAR_EXPRESSION "PBVR_TIME_STEPS_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
endif()

# A time series of a static mesh through the filter (test_static_mesh.py):
# tets, hexahedra and image data read from .pvd series, and a Calculator on
# one grid; the later steps keep the first step's converted structure and
# make, bit for bit, a fresh filter's particles; moved points convert again.
if(PBVR_PVPYTHON)
  add_test(NAME filter.static_mesh
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_static_mesh.py
            $<TARGET_FILE:PBVR> ${CMAKE_CURRENT_BINARY_DIR}/static_mesh)
  set_tests_properties(filter.static_mesh PROPERTIES TIMEOUT 300 LABELS filter
    PASS_REGULAR_EXPRESSION "PBVR_STATIC_MESH_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
endif()

# Bad input: the errors and warnings a user gets, asserted by their text.
if(PBVR_PVPYTHON)
  add_test(NAME filter.bad_input
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_bad_input.py $<TARGET_FILE:PBVR>)
  set_tests_properties(filter.bad_input PROPERTIES TIMEOUT 300 LABELS filter)
endif()

pbvr_kept_passes_only()
