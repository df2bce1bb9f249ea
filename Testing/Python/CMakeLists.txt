# The filter driven from pvpython and pvbatch, as a user would.
find_program(PBVR_PVPYTHON pvpython)
find_program(PBVR_PVBATCH pvbatch)
foreach(exe IN ITEMS PVPYTHON PVBATCH)
  if(PBVR_${exe})
    string(TOLOWER ${exe} name)
    add_test(NAME filter.${name}
      COMMAND ${PBVR_${exe}} ${CMAKE_CURRENT_SOURCE_DIR}/test_filter.py
              $<TARGET_FILE:PBVR> $<TARGET_FILE:pbvr-bench> ${PROJECT_SOURCE_DIR}/../shared/data)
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

# The view deciding what is sampled: orbits, zooms, pans, one eighth, and
# SPX's brightness across zooms (skipped without ../shared/data).
if(PBVR_PVPYTHON)
  add_test(NAME representation.view
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_view_sampling.py
            $<TARGET_FILE:PBVR> ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/../shared/data)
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

# spx.vtu opened, then PBVR picked, a colour-map edit, a preset and a custom
# rescale (opacity too) done in the GUI by XML playback, each checked from the
# Python shell (gui_pbvr_check.py): picture, NumberOfSamplings, a baseline.
if(PBVR_PARAVIEW)
  configure_file(gui_pbvr.xml.in gui_pbvr.xml @ONLY)
  add_test(NAME gui.pbvr
    COMMAND ${PBVR_PARAVIEW} --dr --plugin-search-paths=$<TARGET_FILE_DIR:PBVR> --plugins=PBVR
            --script=${CMAKE_CURRENT_SOURCE_DIR}/gui_pbvr_setup.py
            --test-script=${CMAKE_CURRENT_BINARY_DIR}/gui_pbvr.xml --exit)
  set_tests_properties(gui.pbvr PROPERTIES TIMEOUT 300 LABELS gui
    ENVIRONMENT "PBVR_GUI_DATA=${PROJECT_SOURCE_DIR}/../shared/data/spx.vtu;PBVR_GUI_DIR=${CMAKE_CURRENT_BINARY_DIR}/gui_pbvr;PBVR_GUI_BASELINE=${PROJECT_SOURCE_DIR}/Testing/Data/Baseline/gui-spx-pbvr.png"
    PASS_REGULAR_EXPRESSION "PBVR_GUI_PBVR_OK"
    SKIP_REGULAR_EXPRESSION "PBVR_GUI_SKIP"
    FAIL_REGULAR_EXPRESSION "PBVR_GUI_FAIL;Traceback;Success =  false;event FAILED;Couldn.t find object")
endif()

# The Sampling Method combo box in the properties panel, clicked to Layered
# and to Layered (paper) by XML playback: each click samples again and draws.
if(PBVR_PARAVIEW)
  configure_file(gui_sampling_method.xml.in gui_sampling_method.xml @ONLY)
  add_test(NAME gui.sampling_method
    COMMAND ${PBVR_PARAVIEW} --dr --plugin-search-paths=$<TARGET_FILE_DIR:PBVR> --plugins=PBVR
            --script=${CMAKE_CURRENT_SOURCE_DIR}/gui_pbvr_setup.py
            --test-script=${CMAKE_CURRENT_BINARY_DIR}/gui_sampling_method.xml --exit)
  set_tests_properties(gui.sampling_method PROPERTIES TIMEOUT 300 LABELS gui
    ENVIRONMENT "PBVR_GUI_DATA=${PROJECT_SOURCE_DIR}/../shared/data/spx.vtu;PBVR_GUI_DIR=${CMAKE_CURRENT_BINARY_DIR}/gui_sampling_method"
    PASS_REGULAR_EXPRESSION "PBVR_GUI_SAMPLING_OK"
    SKIP_REGULAR_EXPRESSION "PBVR_GUI_SKIP"
    FAIL_REGULAR_EXPRESSION "PBVR_GUI_FAIL;Traceback;Success =  false;event FAILED;Couldn.t find object")
endif()

# The mouse in the render view: a right-button drag zooms in and the still
# frame samples for the view; a left-button drag orbits and samples nothing.
if(PBVR_PARAVIEW)
  configure_file(gui_view_zoom.xml.in gui_view_zoom.xml @ONLY)
  add_test(NAME gui.view_zoom
    COMMAND ${PBVR_PARAVIEW} --dr --plugin-search-paths=$<TARGET_FILE_DIR:PBVR> --plugins=PBVR
            --script=${CMAKE_CURRENT_SOURCE_DIR}/gui_pbvr_setup.py
            --test-script=${CMAKE_CURRENT_BINARY_DIR}/gui_view_zoom.xml --exit)
  set_tests_properties(gui.view_zoom PROPERTIES TIMEOUT 300 LABELS gui
    ENVIRONMENT "PBVR_GUI_DATA=${PROJECT_SOURCE_DIR}/../shared/data/spx.vtu;PBVR_GUI_DIR=${CMAKE_CURRENT_BINARY_DIR}/gui_view_zoom"
    PASS_REGULAR_EXPRESSION "PBVR_GUI_VIEW_OK"
    SKIP_REGULAR_EXPRESSION "PBVR_GUI_SKIP"
    FAIL_REGULAR_EXPRESSION "PBVR_GUI_FAIL;Traceback;Success =  false;event FAILED;Couldn.t find object")
endif()

# Distributed sampling and rendering under ParaView's MPI (pvbatch), 1, 2 and 4 ranks.
find_program(PBVR_MPIEXEC mpiexec)
if(PBVR_PVPYTHON AND PBVR_PVBATCH AND PBVR_MPIEXEC)
  add_test(NAME mpi.pvbatch
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi.py
            $<TARGET_FILE:PBVR> ${PBVR_MPIEXEC} ${PBVR_PVBATCH} ${PROJECT_SOURCE_DIR}/../shared/data
            ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(mpi.pvbatch PROPERTIES TIMEOUT 600 LABELS mpi SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "PBVR_MPI_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
endif()

# A pvserver with 2 ranks driven from pvpython.
find_program(PBVR_PVSERVER pvserver)
if(PBVR_PVPYTHON AND PBVR_PVSERVER AND PBVR_MPIEXEC)
  add_test(NAME mpi.pvserver
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_pvserver.py
            $<TARGET_FILE:PBVR> ${PBVR_MPIEXEC} ${PBVR_PVSERVER} ${PROJECT_SOURCE_DIR}/../shared/data
            ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(mpi.pvserver PROPERTIES TIMEOUT 300 LABELS mpi SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "PBVR_PVSERVER_OK" FAIL_REGULAR_EXPRESSION "FAIL ;Traceback")
endif()

# Bad input: the errors and warnings a user gets, asserted by their text.
if(PBVR_PVPYTHON)
  add_test(NAME filter.bad_input
    COMMAND ${PBVR_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_bad_input.py $<TARGET_FILE:PBVR>)
  set_tests_properties(filter.bad_input PROPERTIES TIMEOUT 300 LABELS filter)
endif()
