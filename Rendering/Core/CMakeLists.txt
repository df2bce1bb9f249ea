# The CPU splatting core of the particle mapper, and the per-pass depth
# compositing of several ranks' passes: no VTK types.
add_library(pbvr_splat STATIC pbvr_splat.c pbvr_splat_project.c pbvr_splat_depth.c pbvr_splat_sums.c pbvr_splat_noise.c
  pbvr_splat_region.c
  pbvr_composite.c)
target_include_directories(pbvr_splat PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pbvr_splat PUBLIC OpenMP::OpenMP_C m)
set_target_properties(pbvr_splat PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(pbvr_splat PRIVATE -Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion -fno-semantic-interposition
    -ffp-contract=off) # the same sums on every processor (no fused multiply-adds)
endif()
