# The public datasets (spx.vtu, bluntfin_tets.vtu, ...; ../shared/data/README.md)
# that some tests read. Without them (-DPBVR_DATA_DIR=/nonexistent configures a
# build as if the folder were absent) the tests that only need a mesh run on
# meshes the project makes, and those that check a dataset's own figures skip.
set(PBVR_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
  "Folder of the public datasets the tests read (spx.vtu, bluntfin_tets.vtu, ...)")
if(IS_DIRECTORY "${PBVR_DATA_DIR}")
  message(STATUS "PBVR: test datasets in ${PBVR_DATA_DIR}")
else()
  message(STATUS "PBVR: no test datasets at ${PBVR_DATA_DIR}: the synthetic variants only; the datasets' own figures skip")
endif()

# The tests of pictures, timings and the GUI draw the kept passes alone
# (PBVR_PROGRESSIVE=off: a still frame adds no progressive passes), as
# their baselines and bounds were measured; the progressive tests and the
# main job's test draw them (docs/progressive.md). Called at the end of
# each folder whose tests draw (a test's properties are set where it is
# made).
function(pbvr_kept_passes_only)
  get_property(dir_tests DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS dir_tests)
    if(NOT t MATCHES "progressive" AND NOT t STREQUAL "main.picture")
      set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT PBVR_PROGRESSIVE=off)
    endif()
  endforeach()
endfunction()

add_subdirectory(Synthetic)
add_subdirectory(Reference)
add_subdirectory(Core)
add_subdirectory(Fuzz)
add_subdirectory(Benchmark)
add_subdirectory(Layout)
if(ParaView_FOUND)
  add_subdirectory(Python)
  add_subdirectory(Rendering)
endif()

