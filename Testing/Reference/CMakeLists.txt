# The independent quadrature that the tests and the benchmark check the core against.
add_library(pbvr_reference STATIC pbvr_reference.c)
target_include_directories(pbvr_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pbvr_reference PUBLIC pbvr_core OpenMP::OpenMP_C m)
