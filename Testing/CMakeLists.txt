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
