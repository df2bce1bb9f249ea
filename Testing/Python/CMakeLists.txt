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
