add_library(pbvr_synthetic STATIC pbvr_synthetic.c)
target_include_directories(pbvr_synthetic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pbvr_synthetic PUBLIC OpenMP::OpenMP_C m)
