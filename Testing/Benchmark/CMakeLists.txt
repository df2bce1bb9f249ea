# pbvr-bench: a program, not a test. Reads .vtu files through VTK where
# ParaView is present.
add_executable(pbvr-bench pbvr_bench.c pbvr_tf_json.c)
target_link_libraries(pbvr-bench PRIVATE pbvr_core pbvr_synthetic pbvr_reference)
if(ParaView_FOUND)
  add_library(pbvr_bench_input STATIC pbvr_bench_input.cxx)
  target_link_libraries(pbvr_bench_input PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOLegacy)
  target_compile_definitions(pbvr-bench PRIVATE PBVR_BENCH_HAVE_VTK)
  target_link_libraries(pbvr-bench PRIVATE pbvr_bench_input)
  set_target_properties(pbvr-bench PROPERTIES LINKER_LANGUAGE CXX)
endif()

# The benchmark run as a user would: its CSV checked, on data the project
# makes, and on SPX and Blunt Fin from PBVR_DATA_DIR (skipped if absent).
add_test(NAME bench.synthetic
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_bench.py $<TARGET_FILE:pbvr-bench> synthetic)
if(ParaView_FOUND)
  add_test(NAME bench.datasets
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_bench.py $<TARGET_FILE:pbvr-bench> datasets
            ${PBVR_DATA_DIR})
  set_tests_properties(bench.datasets PROPERTIES SKIP_RETURN_CODE 77)
endif()

# pbvr-make-mesh: the synthetic mesh as a .pvtu in pieces, for the big-mesh
# benchmark (big_mesh_bench.py).
if(ParaView_FOUND)
  add_executable(pbvr-make-mesh pbvr_make_mesh.cxx)
  target_link_libraries(pbvr-make-mesh PRIVATE pbvr_synthetic VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
endif()
if(ParaView_FOUND)
  find_program(PBVR_BIG_MESH_PVBATCH pvbatch)
  if(PBVR_BIG_MESH_PVBATCH)
    add_test(NAME bench.big_mesh
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_big_mesh.py $<TARGET_FILE:pbvr-make-mesh>
              ${PBVR_BIG_MESH_PVBATCH} $<TARGET_FILE:PBVR> $<TARGET_FILE:pbvr-bench> ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
endif()

# The MPI compositing benchmark (mpi_composite_bench.py) runs and reports
# what the ranks held, on a small mesh.
find_program(PBVR_BENCH_MPIEXEC mpiexec)
if(ParaView_FOUND AND PBVR_BIG_MESH_PVBATCH AND PBVR_BENCH_MPIEXEC)
  add_test(NAME bench.mpi_composite
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_mpi_composite.py $<TARGET_FILE:pbvr-make-mesh>
            ${PBVR_BENCH_MPIEXEC} ${PBVR_BIG_MESH_PVBATCH} $<TARGET_FILE:PBVR> ${CMAKE_CURRENT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench.mpi_composite PROPERTIES TIMEOUT 600 LABELS mpi
    PASS_REGULAR_EXPRESSION "PBVR_MPI_COMPOSITE_BENCH_OK")
endif()

# The time-series benchmark (time_series_bench.py) runs and its plays do
# what it states, on make_meshes.py's series (the synthetic.meshes fixture).
if(ParaView_FOUND AND PBVR_BIG_MESH_PVBATCH)
  add_test(NAME bench.time_series
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_time_series.py ${PBVR_BIG_MESH_PVBATCH}
            $<TARGET_FILE:PBVR> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/time_series
            ${CMAKE_BINARY_DIR}/Testing/Python/meshes/peak-16-series.pvd)
  set_tests_properties(bench.time_series PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED pbvr_meshes
    PASS_REGULAR_EXPRESSION "PBVR_TIME_SERIES_BENCH_OK" FAIL_REGULAR_EXPRESSION "FAIL")
endif()

# The opacity-edit benchmark (opacity_edit_bench.py) runs on a small mesh
# and its chart is drawn.
if(ParaView_FOUND AND PBVR_BIG_MESH_PVBATCH)
  add_test(NAME bench.opacity_edit
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_opacity_edit.py $<TARGET_FILE:pbvr-make-mesh>
            ${PBVR_BIG_MESH_PVBATCH} $<TARGET_FILE:PBVR> ${CMAKE_CURRENT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/opacity_edit)
  set_tests_properties(bench.opacity_edit PROPERTIES TIMEOUT 600 LABELS render
    PASS_REGULAR_EXPRESSION "PBVR_OPACITY_EDIT_BENCH_OK" FAIL_REGULAR_EXPRESSION "FAIL")
endif()

# The view-sampling benchmark (view_sampling_bench.py) runs and measures what
# it states, on a small mesh.
if(ParaView_FOUND AND PBVR_BIG_MESH_PVBATCH)
  add_test(NAME bench.view_sampling
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_view_sampling.py $<TARGET_FILE:pbvr-make-mesh>
            ${PBVR_BIG_MESH_PVBATCH} $<TARGET_FILE:PBVR> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench.view_sampling PROPERTIES TIMEOUT 600 LABELS render
    PASS_REGULAR_EXPRESSION "PBVR_VIEW_BENCH_OK")
endif()

# The failure-mode study's stated findings, on a few of its cases.
add_test(NAME bench.failure_study
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_failure_study.py $<TARGET_FILE:pbvr-bench>)

pbvr_kept_passes_only()
