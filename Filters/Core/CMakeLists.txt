# The sampling core: no VTK types, one file per idea.
add_library(pbvr_core STATIC
  pbvr_cells.c
  pbvr_classify.c
  pbvr_colors.c
  pbvr_density.c
  pbvr_error.c
  pbvr_exact.c
  pbvr_gradient.c
  pbvr_hash.c
  pbvr_hierarchy.c
  pbvr_layered.c
  pbvr_layered_index.c
  pbvr_layered_shift.c
  pbvr_params.c
  pbvr_mesh.c
  pbvr_method.c
  pbvr_montecarlo.c
  pbvr_pregen.c
  pbvr_previous.c
  pbvr_rejection.c
  pbvr_sampler.c
  pbvr_sizing.c
  pbvr_staging.c
  pbvr_tet.c
  pbvr_thinning.c
  pbvr_view.c)
target_include_directories(pbvr_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pbvr_core PUBLIC OpenMP::OpenMP_C m)
set_target_properties(pbvr_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(pbvr_core PRIVATE -Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion -fno-semantic-interposition)
endif()
# The index must count exactly as the scan does: the same expression, with
# no fused multiply-add in one place and not the other. The files split off
# pbvr_layered.c (pre-generation, the box's F, the shifted passes: what the
# slab, the insertion test and the shifted sets read) keep it too, so that
# the pre-generated particles and the layered cells stay the same bit for
# bit on targets that fuse.
set_source_files_properties(pbvr_layered.c pbvr_layered_index.c pbvr_layered_shift.c pbvr_pregen.c
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
