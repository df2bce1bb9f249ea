# The source tree's rules (check_layout.py): file and function sizes, one
# place for each particle array name and each sampling method's label.
find_program(PBVR_PYTHON3 NAMES python3)
if(PBVR_PYTHON3)
  add_test(NAME layout.rules COMMAND ${PBVR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_layout.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(layout.rules PROPERTIES TIMEOUT 60 LABELS layout)
endif()
